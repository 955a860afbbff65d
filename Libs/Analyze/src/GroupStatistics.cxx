#include "pssm/Analyze/GroupStatistics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Statistics/GroupTests.h"
#include "pssm/Statistics/ParallelAnalysis.h"
#include "pssm/Statistics/Random.h"

namespace pssm {

void computeParallelAnalysis(AnalysisResults& results, const GroupStatisticsOptions& options) {
  const ParallelAnalysisResult pa = parallelAnalysis(
      results.shapes, {options.parallelAnalysisPermutations, options.parallelAnalysisPercentile, options.seed});
  const Eigen::Index K = results.eigenvalues.size();
  results.parallelAnalysisModes = int(std::min<Eigen::Index>(pa.retainedModes, K));
  results.parallelAnalysisThreshold = pa.threshold.head(std::min<Eigen::Index>(K, pa.threshold.size()));
}

namespace {

std::vector<int> groupIndices(const AnalysisResults& r) {
  std::vector<int> labels;
  for (const auto& g : r.groupLabels) {
    const auto it = std::find(r.groupNames.begin(), r.groupNames.end(), g);
    if (it == r.groupNames.end()) throw InvalidArgument("group statistics: label '" + g + "' is not in groupNames");
    labels.push_back(int(it - r.groupNames.begin()));
  }
  return labels;
}

Matrix selectColumns(const Matrix& X, const std::vector<Eigen::Index>& cols) {
  Matrix S(X.rows(), Eigen::Index(cols.size()));
  for (std::size_t i = 0; i < cols.size(); ++i) S.col(Eigen::Index(i)) = X.col(cols[i]);
  return S;
}

}  // namespace

void computeGroupStatistics(AnalysisResults& r, const GroupStatisticsOptions& options) {
  r.groupComparisons.clear();
  if (r.groupLabels.empty() || r.groupNames.size() < 2) {
    r.pairCorrection = "none";
    return;
  }
  if (r.groupLabels.size() != std::size_t(r.shapes.cols()))
    throw InvalidArgument("group statistics: " + std::to_string(r.groupLabels.size()) + " group labels for " +
                          std::to_string(r.shapes.cols()) + " shapes");
  const std::vector<int> labels = groupIndices(r);
  for (std::size_t g = 0; g < r.groupNames.size(); ++g) {
    const auto n = std::count(labels.begin(), labels.end(), int(g));
    if (n < 2)
      throw InvalidArgument("group '" + r.groupNames[g] + "' has " + std::to_string(n) +
                            " member(s); every group needs at least 2 for a group comparison");
  }
  const Eigen::Index K = r.eigenvalues.size();
  if (K < 1) throw InvalidArgument("group statistics: the PCA has no modes (zero variance)");
  const Eigen::Index modes = std::clamp<Eigen::Index>(r.parallelAnalysisModes, 1, K);
  if (r.parallelAnalysisModes < 1)
    log::warning("parallel analysis retained no mode; the group tests use the first PCA mode");
  const Matrix X = r.scores.leftCols(modes).transpose();  // modes x N

  const std::vector<PairwiseTest> tests = pairwiseHotelling(X, labels, {options.permutations, options.seed});
  r.pairCorrection = tests.size() > 1 ? "fdr_bh" : "none";
  int pairIndex = 0;
  for (const PairwiseTest& t : tests) {
    GroupComparison c;
    c.groupA = r.groupNames[std::size_t(t.groupA)];
    c.groupB = r.groupNames[std::size_t(t.groupB)];
    std::vector<Eigen::Index> members, inA, inB;
    std::vector<int> group;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      if (labels[i] != t.groupA && labels[i] != t.groupB) continue;
      members.push_back(Eigen::Index(i));
      group.push_back(labels[i] == t.groupB ? 1 : 0);
      (labels[i] == t.groupB ? inB : inA).push_back(Eigen::Index(i));
    }
    c.countA = int(inA.size());
    c.countB = int(inB.size());
    c.meanA = selectColumns(r.shapes, inA).rowwise().mean();
    c.meanB = selectColumns(r.shapes, inB).rowwise().mean();
    c.meanDifference = r.toPoints(c.meanB - c.meanA);
    c.differenceMagnitude = c.meanDifference.rowwise().norm();

    const ParticleTestResult pt = particleHotelling(
        selectColumns(r.shapes, members), r.dims, group,
        {options.particlePermutations, deriveSeed(options.seed, 2000003ULL + std::uint64_t(pairIndex))});
    c.particleT2 = pt.t2;
    c.particlePValues = pt.pValues;
    c.particlePValuesFdr = pt.pValuesFdr;

    c.modesUsed = t.modesUsed;
    c.hotellingT2 = t.parametric.t2;
    c.fStatistic = t.parametric.f;
    c.fDf1 = t.parametric.df1;
    c.fDf2 = t.parametric.df2;
    c.fPValue = t.parametric.pValue;
    c.permutationPValue = t.permutationPValue;
    c.permutations = options.permutations;
    c.permutationPValueAdjusted = t.adjustedPValue;

    Vector w = r.modes.leftCols(t.modesUsed) * t.ldaDirection;
    const double norm = w.norm();
    c.ldaDirection = norm > 0 ? Vector(w / norm) : Vector::Zero(r.shapes.rows());
    c.ldaDisplacement = r.toPoints(c.ldaDirection);
    r.groupComparisons.push_back(std::move(c));
    ++pairIndex;
  }
  updateNormalDisplacements(r);
}

void updateNormalDisplacements(AnalysisResults& r) {
  for (GroupComparison& c : r.groupComparisons) {
    if (r.meanNormals.rows() != r.particles || r.meanNormals.cols() != r.dims || r.particles == 0) {
      c.normalDisplacement.resize(0);
      continue;
    }
    c.normalDisplacement = (c.meanDifference.array() * r.meanNormals.array()).rowwise().sum().matrix();
  }
}

PointMatrix normalsAtNearestVertices(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& V,
                                     const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F,
                                     const PointMatrix& points) {
  if (V.rows() == 0 || F.rows() == 0) return PointMatrix();
  if (points.cols() != 3) throw InvalidArgument("normalsAtNearestVertices: points must be n x 3");
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> N = decltype(N)::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length = twice the area: area weighting
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  PointMatrix out(points.rows(), 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Index best = 0;
    double bestD = std::numeric_limits<double>::infinity();
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      const double d = (V.row(v) - points.row(i)).squaredNorm();
      if (d < bestD) {
        bestD = d;
        best = v;
      }
    }
    const Eigen::Vector3d n = N.row(best);
    const double len = n.norm();
    out.row(i) = len > 0 ? Eigen::RowVector3d(n.transpose() / len) : Eigen::RowVector3d::Zero();
  }
  return out;
}

}  // namespace pssm
