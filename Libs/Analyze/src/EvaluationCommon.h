#pragma once
// Helpers shared by the two evaluation definitions (private to Analyze).
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Types.h"

namespace pssm::evaluation {

/// Sum over particles of |a_j - b_j| (a, b shape vectors, dims coordinates per particle).
inline double summedParticleDistance(const Eigen::Ref<const Vector>& a, const Eigen::Ref<const Vector>& b, int dims) {
  const Eigen::Index M = a.size() / dims;
  if (dims == 3) {  // fixed-size columns: the hot loop of specificity
    using Cols = Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>>;
    return (Cols(a.data(), 3, M) - Cols(b.data(), 3, M)).colwise().norm().sum();
  }
  using Cols = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>>;
  return (Cols(a.data(), dims, M) - Cols(b.data(), dims, M)).colwise().norm().sum();
}

/// Mean over particles of |a_j - b_j|.
inline double meanParticleDistance(const Eigen::Ref<const Vector>& a, const Eigen::Ref<const Vector>& b, int dims) {
  return summedParticleDistance(a, b, dims) / double(a.size() / dims);
}

/// Mean over particles of |a_j - b_j|^2.
inline double meanSquaredParticleDistance(const Eigen::Ref<const Vector>& a, const Eigen::Ref<const Vector>& b,
                                          int dims) {
  return (a - b).squaredNorm() / double(a.size() / dims);
}

/// Standard error of the mean of `values` (sample standard deviation / sqrt(n)); 0 for n < 2.
inline double standardError(const Vector& values) {
  const Eigen::Index n = values.size();
  if (n < 2) return 0.0;
  const double m = values.mean();
  return std::sqrt((values.array() - m).square().sum() / double(n - 1) / double(n));
}

inline void checkEvaluationInput(const Matrix& shapes, int dims, int samples) {
  if (dims < 1 || shapes.rows() == 0 || shapes.rows() % dims != 0)
    throw InvalidArgument("evaluation: shape vectors of length " + std::to_string(shapes.rows()) +
                          " are not whole particles of dimension " + std::to_string(dims));
  if (shapes.cols() < 3)
    throw InvalidArgument("evaluation: need at least 3 shapes, got " + std::to_string(shapes.cols()));
  if (!shapes.allFinite()) throw InvalidArgument("evaluation: shape matrix has non-finite entries");
  if (samples < 2) throw InvalidArgument("evaluation: specificity needs at least 2 samples");
}

}  // namespace pssm::evaluation
