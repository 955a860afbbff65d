// The reference definition of compactness, generalization and specificity: the same formulas,
// decompositions (Eigen::JacobiSVD) and random-number generator as the reference system's
// ShapeEvaluation (reference notes 5.2), so results agree to rounding. Standard errors are
// ParticleSSM's addition (the reference reports none); docs/algorithms/evaluation.md.
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "EvaluationCommon.h"
#include "pssm/Analyze/Evaluation.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

// The reference computes the full D x D U and uses its first N-1 columns. Eigen's thin U is
// exactly those columns (the Householder Q of the QR preconditioner applied to the first N-1
// columns of the identity; EvaluationTest checks bitwise equality, null-space column included),
// at O(D N^2) instead of O(D^2 N) time and O(D N) instead of O(D^2) memory.
constexpr auto kReferenceU = Eigen::ComputeThinU;

Vector referenceCompactness(const Matrix& Y, Vector& se) {
  const Eigen::Index D = Y.rows(), N = Y.cols();
  Eigen::JacobiSVD<Matrix> svd(Y);
  const Eigen::ArrayXd S = svd.singularValues().array().square() / double(N * D);
  const Eigen::Index K = N - 1;
  Vector cumsum(K);
  cumsum(0) = S(0);
  for (Eigen::Index i = 1; i < K; ++i) cumsum(i) = cumsum(i - 1) + S(i);
  const double total = S.sum();
  cumsum /= total;
  // Davies' standard error of an eigenvalue, sqrt(2/N) lambda, summed and scaled like the curve.
  se = cumsum * std::sqrt(2.0 / double(N));
  return cumsum;
}

void referenceGeneralization(const Matrix& P, int dims, Vector& value, Vector& se) {
  const Eigen::Index D = P.rows(), N = P.cols();
  Matrix dist(N - 1, N);  // dist(mode - 1, leave)
#pragma omp parallel for schedule(dynamic)
  for (Eigen::Index leave = 0; leave < N; ++leave) {
    Matrix Y(D, N - 1);
    Y.leftCols(leave) = P.leftCols(leave);
    Y.rightCols(N - leave - 1) = P.rightCols(N - leave - 1);
    const Vector mu = Y.rowwise().mean();
    Y.colwise() -= mu;
    const Vector ytest = P.col(leave);
    Eigen::JacobiSVD<Matrix> svd(Y, kReferenceU);
    for (Eigen::Index mode = 1; mode < N; ++mode) {
      const auto epsi = svd.matrixU().leftCols(mode);
      const Vector betas = epsi.transpose() * (ytest - mu);
      const Vector rec = epsi * betas + mu;
      dist(mode - 1, leave) = evaluation::meanParticleDistance(rec, ytest, dims);
    }
  }
  value.resize(N - 1);
  se.resize(N - 1);
  for (Eigen::Index m = 0; m < N - 1; ++m) {
    double total = 0;
    for (Eigen::Index leave = 0; leave < N; ++leave) total += dist(m, leave);  // leave order, as the reference
    value(m) = total / double(N);
    se(m) = evaluation::standardError(dist.row(m).transpose());
  }
}

void referenceSpecificity(const Matrix& P, int dims, int samples, Vector& value, Vector& se) {
  const Eigen::Index D = P.rows(), N = P.cols();
  const Eigen::Index M = D / dims;
  const Vector mu = P.rowwise().mean();
  Matrix Y = P;
  Y.colwise() -= mu;
  Eigen::JacobiSVD<Matrix> svd(Y, kReferenceU);
  const Vector allValues = svd.singularValues();

  // One generator and one distribution for the whole curve, as the reference's static ones
  // (their state carries over from k to k+1). The reference-compatible path is the only place in
  // ParticleSSM that uses std::normal_distribution: its exact sequence is libstdc++'s.
  std::mt19937 gen(1);
  std::normal_distribution<double> normal;
  value.resize(N - 1);
  se.resize(N - 1);
  for (Eigen::Index k = 1; k < N; ++k) {
    // Sample covariance diag(s_1..s_k) (singular values as variances: the reference's quirk),
    // square root taken through SelfAdjointEigenSolver as in the reference.
    const Matrix covariance = allValues.head(k).asDiagonal();
    Eigen::SelfAdjointEigenSolver<Matrix> eig(covariance);
    const Matrix transform = eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal();
    Matrix betas(k, samples);
    for (int i = 0; i < samples; ++i) {
      Vector z(k);
      for (Eigen::Index j = 0; j < k; ++j) z(j) = normal(gen);
      betas.col(i) = transform * z;
    }
    const Matrix points = (svd.matrixU().leftCols(k) * betas).colwise() + mu;
    Vector closest(samples);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < samples; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < N; ++j)
        best = std::min(best, evaluation::summedParticleDistance(P.col(j), points.col(i), dims));
      closest(i) = best / double(M);
    }
    value(k - 1) = closest.mean();
    se(k - 1) = evaluation::standardError(closest);
  }
}

}  // namespace

EvaluationCurves evaluateReference(const Matrix& shapes, int dims, int samples) {
  evaluation::checkEvaluationInput(shapes, dims, samples);
  EvaluationCurves c;
  c.definition = "reference";
  const Eigen::Index N = shapes.cols();
  for (Eigen::Index k = 1; k < N; ++k) c.modes.push_back(int(k));
  Matrix Y = shapes;
  Y.colwise() -= shapes.rowwise().mean();
  c.compactness = referenceCompactness(Y, c.compactnessSe);
  referenceGeneralization(shapes, dims, c.generalization, c.generalizationSe);
  referenceSpecificity(shapes, dims, samples, c.specificity, c.specificitySe);
  return c;
}

}  // namespace pssm
