#include "pssm/Statistics/ParallelAnalysis.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/PCA.h"
#include "pssm/Statistics/Random.h"

namespace pssm {

double percentileOf(std::vector<double> values, double percentile) {
  if (values.empty()) throw InvalidArgument("percentileOf: no values");
  if (!(percentile >= 0 && percentile <= 100)) throw InvalidArgument("percentileOf: percentile must be in [0, 100]");
  std::sort(values.begin(), values.end());
  const double pos = (double(values.size()) - 1.0) * percentile / 100.0;
  const std::size_t lo = std::size_t(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = pos - double(lo);
  return values[lo] + frac * (values[hi] - values[lo]);
}

ParallelAnalysisResult parallelAnalysis(const Matrix& shapes, const ParallelAnalysisOptions& options) {
  if (shapes.cols() < 3)
    throw InvalidArgument("parallelAnalysis: need at least 3 shapes, got " + std::to_string(shapes.cols()));
  if (options.permutations < 1) throw InvalidArgument("parallelAnalysis: permutations must be >= 1");
  if (!(options.percentile > 0 && options.percentile <= 100))
    throw InvalidArgument("parallelAnalysis: percentile must be in (0, 100]");
  ParallelAnalysisResult r;
  r.observed = covarianceEigenvalues(shapes);
  const Eigen::Index K = r.observed.size();
  const Eigen::Index D = shapes.rows(), N = shapes.cols();

  Matrix permutedEigenvalues(K, options.permutations);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < options.permutations; ++k) {
    Random rng(deriveSeed(options.seed, std::uint64_t(k)));
    Matrix P(D, N);
    std::vector<Eigen::Index> order(static_cast<std::size_t>(N));
    for (Eigen::Index row = 0; row < D; ++row) {
      for (Eigen::Index i = 0; i < N; ++i) order[std::size_t(i)] = i;
      rng.shuffle(order);
      for (Eigen::Index i = 0; i < N; ++i) P(row, i) = shapes(row, order[std::size_t(i)]);
    }
    permutedEigenvalues.col(k) = covarianceEigenvalues(P);
  }
  r.threshold.resize(K);
  for (Eigen::Index i = 0; i < K; ++i) {
    std::vector<double> v(std::size_t(options.permutations));
    for (int k = 0; k < options.permutations; ++k) v[std::size_t(k)] = permutedEigenvalues(i, k);
    r.threshold(i) = percentileOf(std::move(v), options.percentile);
  }
  while (r.retainedModes < K && r.observed(r.retainedModes) > r.threshold(r.retainedModes)) ++r.retainedModes;
  return r;
}

}  // namespace pssm
