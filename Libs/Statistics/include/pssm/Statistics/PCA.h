#pragma once
// Principal component analysis of a shape matrix (D x N, one column per shape).
//
// With D >> N (the usual case: D = 3 x particles) the D x D covariance is never formed: the
// N x N Gram matrix G = Y^T Y of the centred data Y is decomposed with SelfAdjointEigenSolver,
// and mode i is Y v_i / sqrt(mu_i) (the dual trick). With D <= N the D x D scatter Y Y^T is
// decomposed directly. Eigenvalues are variances lambda = s^2 / (N - 1) (s the singular values
// of Y), in descending order.
#include "pssm/Common/Types.h"

namespace pssm {

struct PcaOptions {
  /// Modes whose eigenvalue is below relativeTolerance * largest eigenvalue are dropped (they are
  /// rounding noise: a centred N-shape matrix has rank <= N - 1).
  double relativeTolerance = 1e-10;
  /// Keep at most this many modes (<= 0: all non-degenerate modes).
  int maxModes = 0;
};

struct PcaResult {
  Vector mean;         ///< D
  Vector eigenvalues;  ///< K, descending, > 0
  Matrix modes;        ///< D x K, orthonormal; sign fixed so the largest-magnitude entry is positive
  Matrix scores;       ///< N x K: modes^T (x_n - mean)
  /// Total variance: sum of all eigenvalues, the dropped ones included (trace of the covariance).
  double totalVariance = 0;
};

/// PCA of `shapes` (D x N, N >= 2). K = 0 when all shapes are identical. Throws InvalidArgument
/// for N < 2 or non-finite entries.
PcaResult computePca(const Matrix& shapes, const PcaOptions& options = {});

/// Only the eigenvalues (descending, all min(D, N-1) of them, degenerate ones included) of the
/// sample covariance of `shapes` (D x N): the cheap path used by parallel analysis.
Vector covarianceEigenvalues(const Matrix& shapes);

/// Largest principal angle (radians) between the column spaces of A and B (both D x k, any
/// scaling): 0 when they span the same subspace.
double largestPrincipalAngle(const Matrix& A, const Matrix& B);

}  // namespace pssm
