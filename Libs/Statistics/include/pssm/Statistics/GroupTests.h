#pragma once
// Group comparisons built on the two-sample Hotelling test: per-particle tests with permutations
// and FDR, and all pairwise global tests for more than two groups.
#include <vector>

#include "pssm/Statistics/Hotelling.h"

namespace pssm {

struct ParticleTestResult {
  Vector t2;        ///< per particle: two-sample T^2 of its dims coordinates
  Vector pValues;   ///< per particle: permutation p-value (B + 1) / (P + 1)
  Vector pValuesFdr;///< Benjamini-Hochberg adjusted pValues
};

/// Per-particle test. shapes: D x n (D = dims * particles, particle j at rows dims*j..), group:
/// 0/1 per column. The same P label permutations are used for every particle (so the p-values
/// keep their spatial dependence, as FDR under positive dependence allows).
ParticleTestResult particleHotelling(const Matrix& shapes, int dims, const std::vector<int>& group,
                                     const PermutationOptions& options);

struct PairwiseTest {
  int groupA = 0, groupB = 0;  ///< label values compared (A < B)
  int modesUsed = 0;           ///< variables used: min(X.rows(), nA + nB - 2)
  HotellingResult parametric;
  double permutationPValue = 1;
  double adjustedPValue = 1;   ///< Benjamini-Hochberg over all pairs (= raw with one pair)
  Vector ldaDirection;         ///< unit, in the space of the first modesUsed rows of X
};

/// All pairs a < b of the labels 0..G-1 (G >= 2, every label with >= 2 members); X: p x n
/// (e.g. PCA scores, rows = modes). Each pair uses the first min(p, nA + nB - 2) rows of X
/// restricted to its members, the parametric F test and a permutation test within the pair
/// (PermutationOptions seed mixed with the pair index); permutation p-values are then adjusted
/// by Benjamini-Hochberg across pairs.
std::vector<PairwiseTest> pairwiseHotelling(const Matrix& X, const std::vector<int>& labels,
                                            const PermutationOptions& options);

}  // namespace pssm
