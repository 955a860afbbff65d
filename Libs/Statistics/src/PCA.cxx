#include "pssm/Statistics/PCA.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

void checkShapes(const Matrix& shapes, const char* who) {
  if (shapes.cols() < 2)
    throw InvalidArgument(std::string(who) + ": need at least 2 shapes, got " + std::to_string(shapes.cols()));
  if (shapes.rows() < 1) throw InvalidArgument(std::string(who) + ": shapes have no coordinates");
  if (!shapes.allFinite()) throw InvalidArgument(std::string(who) + ": shape matrix has non-finite entries");
}

// Symmetric eigen-decomposition with eigenvalues descending (SelfAdjointEigenSolver gives them
// ascending).
void descendingEigen(const Matrix& S, Vector& values, Matrix* vectors) {
  Eigen::SelfAdjointEigenSolver<Matrix> eig(S, vectors ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) throw NumericalError("PCA: symmetric eigen-decomposition failed");
  values = eig.eigenvalues().reverse();
  if (vectors) *vectors = eig.eigenvectors().rowwise().reverse();
}

}  // namespace

PcaResult computePca(const Matrix& shapes, const PcaOptions& options) {
  checkShapes(shapes, "computePca");
  const Eigen::Index D = shapes.rows(), N = shapes.cols();
  PcaResult r;
  r.mean = shapes.rowwise().mean();
  const Matrix Y = shapes.colwise() - r.mean;

  Vector mu;     // eigenvalues of the scatter (s^2), descending
  Matrix modes;  // D x (candidates)
  if (D > N) {
    Matrix V;
    descendingEigen(Y.transpose() * Y, mu, &V);
    modes = Y * V;  // column i has norm sqrt(mu_i); normalised below
  } else {
    descendingEigen(Y * Y.transpose(), mu, &modes);
  }
  mu = mu.cwiseMax(0.0);
  r.totalVariance = mu.sum() / double(N - 1);

  const Eigen::Index maxK = std::min<Eigen::Index>(N - 1, mu.size());
  Eigen::Index K = 0;
  while (K < maxK && mu(K) > 0 && mu(K) > options.relativeTolerance * mu(0)) ++K;
  if (options.maxModes > 0) K = std::min<Eigen::Index>(K, options.maxModes);

  r.eigenvalues = mu.head(K) / double(N - 1);
  r.modes.resize(D, K);
  for (Eigen::Index i = 0; i < K; ++i) {
    Vector u = modes.col(i);
    u.normalize();
    Eigen::Index imax = 0;
    u.cwiseAbs().maxCoeff(&imax);
    if (u(imax) < 0) u = -u;
    r.modes.col(i) = u;
  }
  r.scores = Y.transpose() * r.modes;
  return r;
}

Vector covarianceEigenvalues(const Matrix& shapes) {
  checkShapes(shapes, "covarianceEigenvalues");
  const Eigen::Index D = shapes.rows(), N = shapes.cols();
  const Matrix Y = shapes.colwise() - shapes.rowwise().mean();
  Vector mu;
  if (D > N)
    descendingEigen(Y.transpose() * Y, mu, nullptr);
  else
    descendingEigen(Y * Y.transpose(), mu, nullptr);
  const Eigen::Index k = std::min<Eigen::Index>(N - 1, mu.size());
  return mu.head(k).cwiseMax(0.0) / double(N - 1);
}

double largestPrincipalAngle(const Matrix& A, const Matrix& B) {
  if (A.rows() != B.rows() || A.cols() == 0 || B.cols() == 0)
    throw InvalidArgument("largestPrincipalAngle: matrices must have the same rows and at least one column");
  const Matrix QA = Eigen::HouseholderQR<Matrix>(A).householderQ() * Matrix::Identity(A.rows(), A.cols());
  const Matrix QB = Eigen::HouseholderQR<Matrix>(B).householderQ() * Matrix::Identity(B.rows(), B.cols());
  Eigen::JacobiSVD<Matrix> svd(QA.transpose() * QB);
  const double smallest = svd.singularValues().minCoeff();
  // With unequal dimensions the angle is that of the smaller space inside the larger one.
  return std::acos(std::clamp(smallest, -1.0, 1.0));
}

}  // namespace pssm
