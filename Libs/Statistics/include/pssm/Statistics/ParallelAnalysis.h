#pragma once
// Horn's parallel analysis: how many PCA modes stand above noise. Each permutation shuffles every
// row (coordinate) of the shape matrix independently across shapes, which keeps each coordinate's
// variance but destroys the correlations; mode i is retained while its eigenvalue exceeds the
// chosen percentile of the i-th eigenvalues of the permuted data sets (retained modes are the
// leading consecutive run).
#include <cstdint>
#include <vector>

#include "pssm/Common/Types.h"

namespace pssm {

struct ParallelAnalysisOptions {
  int permutations = 100;   ///< permuted data sets, >= 1
  double percentile = 95;   ///< threshold percentile in (0, 100], linear interpolation between order statistics
  std::uint64_t seed = 1;   ///< permutation k uses Random(deriveSeed(seed, k))
};

struct ParallelAnalysisResult {
  int retainedModes = 0;  ///< leading modes with observed > threshold
  Vector observed;        ///< eigenvalues of the data (descending, N - 1 of them when D >= N - 1)
  Vector threshold;       ///< percentile of the permuted eigenvalues, same length
};

/// shapes: D x N (N >= 3). InvalidArgument for bad options or input.
ParallelAnalysisResult parallelAnalysis(const Matrix& shapes, const ParallelAnalysisOptions& options = {});

/// Percentile (0..100) of `values` by linear interpolation between order statistics
/// (position (n - 1) * percentile / 100 in the sorted values).
double percentileOf(std::vector<double> values, double percentile);

}  // namespace pssm
