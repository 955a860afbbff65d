// The standard (Davies/Styner) definition of compactness, generalization and specificity, with
// their standard errors; docs/algorithms/evaluation.md. Also the CSV writer of both definitions.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "EvaluationCommon.h"
#include "pssm/Analyze/Evaluation.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Statistics/PCA.h"
#include "pssm/Statistics/Random.h"

namespace pssm {
namespace {

// Leave-one-out: the PCA of the other N-1 shapes reconstructs the left-out one with its first k
// modes (all of them when it has fewer); error = mean squared per-particle distance.
void standardGeneralization(const Matrix& P, int dims, Vector& value, Vector& se) {
  const Eigen::Index D = P.rows(), N = P.cols();
  Matrix err(N - 1, N);
#pragma omp parallel for schedule(dynamic)
  for (Eigen::Index leave = 0; leave < N; ++leave) {
    Matrix train(D, N - 1);
    train.leftCols(leave) = P.leftCols(leave);
    train.rightCols(N - leave - 1) = P.rightCols(N - leave - 1);
    const PcaResult pca = computePca(train);
    const Vector x = P.col(leave);
    const Vector b = pca.modes.transpose() * (x - pca.mean);
    Vector rec = pca.mean;
    for (Eigen::Index k = 1; k < N; ++k) {
      if (k <= b.size()) rec += b(k - 1) * pca.modes.col(k - 1);
      err(k - 1, leave) = evaluation::meanSquaredParticleDistance(rec, x, dims);
    }
  }
  value.resize(N - 1);
  se.resize(N - 1);
  for (Eigen::Index k = 0; k < N - 1; ++k) {
    const Vector row = err.row(k).transpose();
    value(k) = row.mean();
    se(k) = evaluation::standardError(row);
  }
}

// Samples x = mean + sum_i sqrt(lambda_i) z_i u_i, z ~ N(0, I_k); distance to the nearest
// training shape as mean squared per-particle distance.
void standardSpecificity(const Matrix& P, const PcaResult& pca, int dims, const EvaluationOptions& options,
                         Vector& value, Vector& se) {
  const Eigen::Index N = P.cols();
  const Eigen::Index K = pca.eigenvalues.size();
  const Eigen::Index M = P.rows() / dims;
  const Vector trainingNorms = (P.colwise() - pca.mean).colwise().squaredNorm().transpose();
  value.resize(N - 1);
  se.resize(N - 1);
  for (Eigen::Index k = 1; k < N; ++k) {
    const Eigen::Index used = std::min(k, K);
    Random rng(deriveSeed(options.seed, std::uint64_t(k)));
    Matrix z(used, options.specificitySamples);
    for (int i = 0; i < options.specificitySamples; ++i)
      for (Eigen::Index j = 0; j < used; ++j) z(j, i) = rng.normal();
    // In the orthonormal mode basis: x - mean = U_k b and U_k^T (y_j - mean) = the first k scores
    // of y_j, so |x - y_j|^2 = |b|^2 + |y_j - mean|^2 - 2 b . scores_j(1..k), with no D-sized work.
    const Matrix b = pca.eigenvalues.head(used).cwiseSqrt().asDiagonal() * z;  // used x samples
    const Matrix cross = pca.scores.leftCols(used) * b;                         // N x samples
    Vector closest(options.specificitySamples);
    for (int i = 0; i < options.specificitySamples; ++i) {
      const double bb = b.col(i).squaredNorm();
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < N; ++j) best = std::min(best, bb + trainingNorms(j) - 2.0 * cross(j, i));
      closest(i) = std::max(best, 0.0) / double(M);
    }
    value(k - 1) = closest.mean();
    se(k - 1) = evaluation::standardError(closest);
  }
}

}  // namespace

EvaluationCurves evaluateStandard(const Matrix& shapes, int dims, const EvaluationOptions& options) {
  evaluation::checkEvaluationInput(shapes, dims, options.specificitySamples);
  EvaluationCurves c;
  c.definition = "standard";
  const Eigen::Index N = shapes.cols();
  for (Eigen::Index k = 1; k < N; ++k) c.modes.push_back(int(k));
  const PcaResult pca = computePca(shapes);
  const Eigen::Index K = pca.eigenvalues.size();
  // Compactness C(k) = sum_{i<=k} lambda_i with Davies' standard error sqrt(2/N) sum lambda_i.
  c.compactness.resize(N - 1);
  double running = 0;
  for (Eigen::Index k = 1; k < N; ++k) {
    if (k <= K) running += pca.eigenvalues(k - 1);
    c.compactness(k - 1) = running;
  }
  c.compactnessSe = c.compactness * std::sqrt(2.0 / double(N));
  standardGeneralization(shapes, dims, c.generalization, c.generalizationSe);
  standardSpecificity(shapes, pca, dims, options, c.specificity, c.specificitySe);
  return c;
}

void writeEvaluationCsv(const std::string& path, const EvaluationCurves& c) {
  const std::size_t n = c.modes.size();
  const Vector* columns[] = {&c.compactness, &c.compactnessSe, &c.generalization, &c.generalizationSe,
                             &c.specificity, &c.specificitySe};
  for (const Vector* v : columns) {
    if (std::size_t(v->size()) != n)
      throw InvalidArgument("writeEvaluationCsv: curve lengths differ in the " + c.definition + " evaluation");
    if (!v->allFinite())
      throw NumericalError("evaluation (" + c.definition + "): a non-finite value; " + path + " not written");
  }
  writeFileAtomically(path, [&](std::ostream& o) {
    o << "modes,compactness,compactness_se,generalization,generalization_se,specificity,specificity_se\n";
    for (std::size_t i = 0; i < n; ++i) {
      o << c.modes[i];
      for (const Vector* v : columns) o << ',' << formatDouble17((*v)(Eigen::Index(i)));
      o << '\n';
    }
  });
}

}  // namespace pssm
