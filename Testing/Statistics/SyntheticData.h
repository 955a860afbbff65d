#pragma once
// Synthetic cohorts with known structure for the statistics tests.
#include <Eigen/QR>

#include "pssm/Common/Types.h"
#include "pssm/Statistics/Random.h"

namespace pssm::test {

/// D x k matrix with orthonormal columns, random but fixed by `seed`.
inline Matrix randomOrthonormal(Eigen::Index D, Eigen::Index k, std::uint64_t seed) {
  Random r(seed);
  Matrix A(D, k);
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < D; ++i) A(i, j) = r.normal();
  return Eigen::HouseholderQR<Matrix>(A).householderQ() * Matrix::Identity(D, k);
}

/// D x N matrix with i.i.d. N(0, sd^2) entries.
inline Matrix gaussianMatrix(Eigen::Index D, Eigen::Index N, double sd, std::uint64_t seed) {
  Random r(seed);
  Matrix X(D, N);
  for (Eigen::Index j = 0; j < N; ++j)
    for (Eigen::Index i = 0; i < D; ++i) X(i, j) = sd * r.normal();
  return X;
}

/// mean + modes * diag(sd) * z + noise: a cohort with planted modes.
inline Matrix plantedCohort(const Matrix& modes, const Vector& sd, Eigen::Index N, double noiseSd, std::uint64_t seed,
                            const Vector* mean = nullptr) {
  const Matrix Z = gaussianMatrix(modes.cols(), N, 1.0, seed);
  Matrix X = modes * sd.asDiagonal() * Z + gaussianMatrix(modes.rows(), N, noiseSd, seed + 1);
  if (mean) X.colwise() += *mean;
  return X;
}

}  // namespace pssm::test
