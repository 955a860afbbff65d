#pragma once
// Group statistics of an analysed cohort (docs/algorithms/group-tests.md): parallel analysis
// chooses the PCA modes of the global test; for every pair of groups: group means, per-particle
// mean differences, the Hotelling T^2 test on the PCA scores (F and permutation p-values), the
// per-particle T^2 permutation test with Benjamini-Hochberg FDR, the linear discriminant mapped
// to shape space; with more than two groups the pair p-values are BH-adjusted across pairs.
#include <cstdint>

#include "pssm/Analyze/AnalysisResults.h"

namespace pssm {

struct GroupStatisticsOptions {
  int permutations = 1000;          ///< label permutations of the global T^2 test
  int particlePermutations = 1000;  ///< label permutations of the per-particle tests
  int parallelAnalysisPermutations = 100;
  double parallelAnalysisPercentile = 95;
  std::uint64_t seed = 1;
};

/// Parallel analysis on results.shapes; fills parallelAnalysisModes and parallelAnalysisThreshold.
/// Needs the PCA fields. (Run whether or not there are groups: it also tells how many modes matter.)
void computeParallelAnalysis(AnalysisResults& results, const GroupStatisticsOptions& options);

/// Fills pairCorrection and groupComparisons from shapes, PCA fields, groupLabels/groupNames and
/// parallelAnalysisModes (the global test uses max(1, that) modes, at most nA + nB - 2 per pair).
/// InvalidArgument when a group has fewer than 2 members. No-op without groups.
void computeGroupStatistics(AnalysisResults& results, const GroupStatisticsOptions& options);

/// Sets normalDisplacement of every comparison from results.meanNormals (empty normals: empty).
void updateNormalDisplacements(AnalysisResults& results);

/// Unit outward normals at `points` (n x 3): the area-weighted vertex normal of the mesh vertex
/// nearest to each point (faces counter-clockwise seen from outside). Empty mesh: empty result.
PointMatrix normalsAtNearestVertices(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& vertices,
                                     const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& faces,
                                     const PointMatrix& points);

}  // namespace pssm
