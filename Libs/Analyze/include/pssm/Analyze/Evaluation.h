#pragma once
// Shape-model evaluation curves over the number of modes k = 1..N-1, in two definitions
// (docs/algorithms/evaluation.md):
//   reference - the reference system's ShapeEvaluation exactly (JacobiSVD of the centred D x N
//               matrix; unsquared mean per-particle distances; specificity with the singular values
//               used as variances, std::mt19937 seeded 1 and std::normal_distribution);
//   standard  - Davies/Styner: eigenvalues lambda = s^2/(N-1) as variances, squared errors,
//               ParticleSSM's own portable random numbers.
// shapes: D x N (D = dims * particles, x y z interleaved per particle), N >= 3.
#include <cstdint>
#include <string>

#include "pssm/Analyze/AnalysisResults.h"

namespace pssm {

struct EvaluationOptions {
  int specificitySamples = 1000;  ///< model samples per k (the reference fixes 1000)
  std::uint64_t seed = 1;         ///< standard definition only: row k uses Random(deriveSeed(seed, k))
};

/// The reference definition. Only compactness and generalization are reproducible to rounding
/// (1e-12 relative); specificity also depends on the standard library's normal_distribution.
/// `samples` is the number of specificity samples (1000 in the reference).
EvaluationCurves evaluateReference(const Matrix& shapes, int dims, int samples = 1000);

/// The standard definition.
EvaluationCurves evaluateStandard(const Matrix& shapes, int dims, const EvaluationOptions& options = {});

/// `modes,compactness,compactness_se,generalization,generalization_se,specificity,specificity_se`,
/// one row per k, 17 significant digits; written atomically. Throws NumericalError if a value is
/// not finite (nothing is written then).
void writeEvaluationCsv(const std::string& path, const EvaluationCurves& curves);

}  // namespace pssm
