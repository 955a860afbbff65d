#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "EllipsoidData.h"
#include "pssm/Analyze/Evaluation.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Threads.h"
#include "pssm/Statistics/PCA.h"
#include "pssm/Statistics/Random.h"

using namespace pssm;

namespace {

double relErr(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Independent route to the reference quantities: the N x N Gram matrix of the centred data and
// SelfAdjointEigenSolver instead of JacobiSVD.
struct GramPca {
  Vector mean, mu;  // mu = s^2, descending
  Matrix U;         // D x r unit columns
  explicit GramPca(const Matrix& X) {
    mean = X.rowwise().mean();
    const Matrix Y = X.colwise() - mean;
    Eigen::SelfAdjointEigenSolver<Matrix> eig(Y.transpose() * Y);
    mu = eig.eigenvalues().reverse();
    const Matrix V = eig.eigenvectors().rowwise().reverse();
    U = Y * V;
    for (Eigen::Index i = 0; i < U.cols(); ++i) U.col(i) /= std::sqrt(std::max(mu(i), 1e-300));
  }
};

double perParticleDistance(const Vector& a, const Vector& b) {
  double s = 0;
  for (Eigen::Index j = 0; j < a.size() / 3; ++j) s += (a.segment<3>(3 * j) - b.segment<3>(3 * j)).norm();
  return s / double(a.size() / 3);
}

}  // namespace

TEST(EvaluationReference, EllipsoidCompactnessAndGeneralizationMatchIndependentComputation) {
  const Matrix P = test::ellipsoidShapes();
  ASSERT_EQ(P.cols(), 15);
  ASSERT_EQ(P.rows(), 3 * 128);
  const Eigen::Index N = P.cols();
  const EvaluationCurves c = evaluateReference(P, 3);
  ASSERT_EQ(c.modes.size(), 14u);

  // Compactness: cumulative fraction of s^2 (the 1/(N D) scaling cancels).
  const GramPca all(P);
  const double total = all.mu.cwiseMax(0.0).sum();
  double running = 0;
  for (Eigen::Index k = 1; k < N; ++k) {
    running += all.mu(k - 1);
    EXPECT_LT(relErr(c.compactness(k - 1), running / total), 1e-12) << "k=" << k;
  }
  // Generalization for k <= N-2 (k = N-1 uses a null-space column of the reference's full U,
  // which only JacobiSVD itself defines).
  for (Eigen::Index k = 1; k <= N - 2; ++k) {
    double sum = 0;
    for (Eigen::Index leave = 0; leave < N; ++leave) {
      Matrix train(P.rows(), N - 1);
      train << P.leftCols(leave), P.rightCols(N - leave - 1);
      const GramPca g(train);
      const Vector x = P.col(leave);
      const Vector rec = g.U.leftCols(k) * (g.U.leftCols(k).transpose() * (x - g.mean)) + g.mean;
      sum += perParticleDistance(rec, x);
    }
    EXPECT_LT(relErr(c.generalization(k - 1), sum / double(N)), 1e-12) << "k=" << k;
  }
  EXPECT_TRUE(std::isfinite(c.generalization(N - 2)));
  for (Eigen::Index k = 0; k < N - 1; ++k) {
    EXPECT_GT(c.compactnessSe(k), 0.0);
    EXPECT_GE(c.generalizationSe(k), 0.0);
    EXPECT_GT(c.specificity(k), 0.0);
    EXPECT_GT(c.specificitySe(k), 0.0);
  }
  EXPECT_NEAR(c.compactness(N - 2), 1.0, 1e-12);
}

TEST(EvaluationReference, SpecificityUsesSingularValuesAsVariancesAndTheStaticSeed) {
  // Recompute the first two rows by hand: mt19937 seeded 1, one normal_distribution for the
  // whole curve; row k = 1 draws beta = sqrt(s_1) z; row k = 2 takes the square root of
  // diag(s_1, s_2) through SelfAdjointEigenSolver, whose eigenvalues ascend, so the first draw
  // of each sample goes to mode 2 and the second to mode 1.
  const Matrix P = test::ellipsoidShapes();
  const Eigen::Index N = P.cols();
  const int samples = 200;
  const EvaluationCurves c = evaluateReference(P, 3, samples);
  const Vector mu = P.rowwise().mean();
  Eigen::JacobiSVD<Matrix> svd(P.colwise() - mu, Eigen::ComputeThinU);
  const Vector s = svd.singularValues();
  std::mt19937 gen(1);
  std::normal_distribution<double> normal;
  auto nearest = [&](const Vector& x) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < N; ++j) best = std::min(best, perParticleDistance(x, P.col(j)));
    return best;
  };
  double sum1 = 0;
  for (int i = 0; i < samples; ++i) sum1 += nearest(mu + svd.matrixU().col(0) * std::sqrt(s(0)) * normal(gen));
  EXPECT_LT(relErr(c.specificity(0), sum1 / samples), 1e-10);
  double sum2 = 0;
  for (int i = 0; i < samples; ++i) {
    const double z0 = normal(gen), z1 = normal(gen);
    const Vector x = mu + svd.matrixU().col(1) * std::sqrt(s(1)) * z0 + svd.matrixU().col(0) * std::sqrt(s(0)) * z1;
    sum2 += nearest(x);
  }
  EXPECT_LT(relErr(c.specificity(1), sum2 / samples), 1e-10);
}

TEST(EvaluationReference, ThinUIsTheReferencesFullUAndLastRowMatchesIt) {
  // The reference takes U from JacobiSVD(ComputeFullU); ParticleSSM takes ComputeThinU. Their
  // first N-1 columns are the same numbers, so even the k = N-1 row (null-space column) agrees.
  const Matrix P = test::ellipsoidShapes();
  const Eigen::Index N = P.cols();
  const EvaluationCurves c = evaluateReference(P, 3, 10);
  double sum = 0;
  for (Eigen::Index leave = 0; leave < N; ++leave) {
    Matrix Y(P.rows(), N - 1);
    Y << P.leftCols(leave), P.rightCols(N - leave - 1);
    const Vector mu = Y.rowwise().mean();
    Y.colwise() -= mu;
    Eigen::JacobiSVD<Matrix> full(Y, Eigen::ComputeFullU), thin(Y, Eigen::ComputeThinU);
    ASSERT_EQ(Matrix(full.matrixU().leftCols(N - 1)), thin.matrixU()) << "leave " << leave;
    const Vector x = P.col(leave);
    const auto U = full.matrixU().leftCols(N - 1);
    sum += perParticleDistance(U * (U.transpose() * (x - mu)) + mu, x);
  }
  EXPECT_LT(relErr(c.generalization(N - 2), sum / double(N)), 1e-12);
}

TEST(EvaluationStandard, SpecificityRowOneByDirectDistances) {
  // Row k = 1 redrawn: Random(deriveSeed(seed, 1)), x = mean + sqrt(lambda_1) z u_1, nearest
  // training shape by the mean squared per-particle distance computed directly in D dimensions.
  const Matrix P = test::ellipsoidShapes();
  const int samples = 300;
  const EvaluationCurves c = evaluateStandard(P, 3, {samples, 9});
  const PcaResult pca = computePca(P);
  Random rng(deriveSeed(9, 1));
  Vector d(samples);
  for (int i = 0; i < samples; ++i) {
    const Vector x = pca.mean + std::sqrt(pca.eigenvalues(0)) * rng.normal() * pca.modes.col(0);
    double best = 1e300;
    for (Eigen::Index j = 0; j < P.cols(); ++j) best = std::min(best, (x - P.col(j)).squaredNorm() / 128.0);
    d(i) = best;
  }
  EXPECT_LT(relErr(c.specificity(0), d.mean()), 1e-9);
  const double sd = std::sqrt((d.array() - d.mean()).square().sum() / (samples - 1));
  EXPECT_LT(relErr(c.specificitySe(0), sd / std::sqrt(double(samples))), 1e-6);
}

TEST(EvaluationStandard, DefinitionsOnEllipsoids) {
  const Matrix P = test::ellipsoidShapes();
  const Eigen::Index N = P.cols();
  const EvaluationCurves c = evaluateStandard(P, 3, {300, 5});
  const PcaResult pca = computePca(P);
  double running = 0;
  for (Eigen::Index k = 1; k < N; ++k) {
    running += k <= pca.eigenvalues.size() ? pca.eigenvalues(k - 1) : 0.0;
    EXPECT_LT(relErr(c.compactness(k - 1), running), 1e-12);
    EXPECT_NEAR(c.compactnessSe(k - 1), running * std::sqrt(2.0 / 15.0), 1e-12 * running);
  }
  // Squared reconstruction error of nested projections never grows with k.
  for (Eigen::Index k = 1; k < N - 1; ++k) EXPECT_LE(c.generalization(k), c.generalization(k - 1) * (1 + 1e-12));
  // Leave-one-out at k = 1 by hand for the first shape.
  {
    const PcaResult loo = computePca(P.rightCols(N - 1));
    const Vector x = P.col(0);
    const Vector rec = loo.mean + loo.modes.col(0) * loo.modes.col(0).dot(x - loo.mean);
    double first = (rec - x).squaredNorm() / 128.0;
    double sum = first;
    for (Eigen::Index leave = 1; leave < N; ++leave) {
      Matrix train(P.rows(), N - 1);
      train << P.leftCols(leave), P.rightCols(N - leave - 1);
      const PcaResult l = computePca(train);
      const Vector y = P.col(leave);
      sum += (l.mean + l.modes.col(0) * l.modes.col(0).dot(y - l.mean) - y).squaredNorm() / 128.0;
    }
    EXPECT_LT(relErr(c.generalization(0), sum / double(N)), 1e-10);
  }
  for (Eigen::Index k = 0; k < N - 1; ++k) {
    EXPECT_GT(c.specificity(k), 0.0);
    EXPECT_GT(c.specificitySe(k), 0.0);
    EXPECT_GT(c.generalizationSe(k), 0.0);
  }
}

TEST(Evaluation, ThreadCountDoesNotChangeResults) {
  const Matrix P = test::ellipsoidShapes();
  setThreadCount(1);
  const EvaluationCurves a = evaluateReference(P, 3, 100), s1 = evaluateStandard(P, 3, {100, 3});
  setThreadCount(2);
  const EvaluationCurves b = evaluateReference(P, 3, 100), s2 = evaluateStandard(P, 3, {100, 3});
  setThreadCount(0);
  EXPECT_EQ(a.compactness, b.compactness);
  EXPECT_EQ(a.generalization, b.generalization);
  EXPECT_EQ(a.specificity, b.specificity);
  EXPECT_EQ(s1.generalization, s2.generalization);
  EXPECT_EQ(s1.specificity, s2.specificity);
}

TEST(Evaluation, CsvFormatAndBadInput) {
  const Matrix P = test::ellipsoidShapes();
  const EvaluationCurves c = evaluateStandard(P.leftCols(4), 3, {50, 1});
  const std::string path = testing::TempDir() + "/evaluation_test.csv";
  writeEvaluationCsv(path, c);
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header, "modes,compactness,compactness_se,generalization,generalization_se,specificity,specificity_se");
  int rows = 0;
  while (std::getline(in, row)) {
    ++rows;
    EXPECT_EQ(row.substr(0, 2), std::to_string(rows) + ",");
    std::stringstream ss(row);
    std::string field;
    std::getline(ss, field, ',');
    std::getline(ss, field, ',');
    EXPECT_NEAR(std::stod(field), c.compactness(rows - 1), 1e-15 * std::abs(c.compactness(rows - 1)));
  }
  EXPECT_EQ(rows, 3);
  EXPECT_THROW(evaluateReference(P.leftCols(2), 3), InvalidArgument);
  EXPECT_THROW(evaluateStandard(P.topRows(10), 3), InvalidArgument);
  EvaluationCurves bad = c;
  bad.specificity(0) = std::nan("");
  EXPECT_THROW(writeEvaluationCsv(path + ".bad", bad), NumericalError);
}
