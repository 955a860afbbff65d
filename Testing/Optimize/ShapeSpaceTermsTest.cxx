// Correspondence terms: finite-difference gradients, curvature = diag of the inverse, dual vs
// primal agreement, determinism helpers, the regularization schedule.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "pssm/Common/Exceptions.h"
#include "pssm/Optimize/ShapeSpaceTerms.h"
#include "ShapeSpaceTestSupport.h"

using namespace pssm;
using pssm::test::randomMatrix;

namespace {

void checkGradient(ShapeSpaceTerm& term, const Matrix& Y, double alpha, double tol) {
  ShapeSpaceEvaluation ev;
  term.evaluate(Y, alpha, ev);
  ASSERT_EQ(ev.gradient.rows(), Y.rows());
  ASSERT_EQ(ev.gradient.cols(), Y.cols());
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> ri(0, int(Y.rows()) - 1), ci(0, int(Y.cols()) - 1);
  for (int k = 0; k < 25; ++k) {
    const int i = ri(rng), j = ci(rng);
    const double fd = pssm::test::centralDifference(term, Y, alpha, i, j, 1e-6);
    EXPECT_NEAR(ev.gradient(i, j), fd, tol * std::max(1.0, std::abs(fd))) << i << "," << j;
  }
}
}  // namespace

TEST(EnsembleEntropy, DualGradientMatchesFiniteDifferences) {
  EnsembleEntropyTerm term;
  checkGradient(term, randomMatrix(30, 8, 1), 0.5, 1e-6);
  checkGradient(term, randomMatrix(30, 8, 2), 0.01, 1e-5);
}

TEST(EnsembleEntropy, PrimalGradientMatchesFiniteDifferences) {
  EnsembleEntropyTerm term;  // 6 rows < 20 shapes: the primal path
  checkGradient(term, randomMatrix(6, 20, 3), 0.3, 1e-6);
}

TEST(EnsembleEntropy, DualAndPrimalAgree) {
  // same matrix seen through both paths: pad rows with zeros to force the dual
  const Matrix Y = randomMatrix(6, 10, 4);
  Matrix Ypad = Matrix::Zero(12, 10);
  Ypad.topRows(6) = Y;
  EnsembleEntropyTerm a, b;
  ShapeSpaceEvaluation ea, eb;
  a.evaluate(Y, 0.2, ea);      // primal
  b.evaluate(Ypad, 0.2, eb);   // dual
  EXPECT_NEAR(ea.energy, eb.energy, 1e-10);
  EXPECT_NEAR((ea.gradient - eb.gradient.topRows(6)).norm(), 0.0, 1e-10);
  EXPECT_NEAR((ea.curvature - eb.curvature).norm(), 0.0, 1e-10);
}

TEST(EnsembleEntropy, CurvatureIsDiagonalOfRegularizedInverse) {
  const Matrix Y = randomMatrix(20, 7, 6);
  EnsembleEntropyTerm term;
  ShapeSpaceEvaluation ev;
  term.evaluate(Y, 0.4, ev);
  const Matrix R = Y.colwise() - Y.rowwise().mean();
  const Matrix P = (R.transpose() * R / 6.0 + 0.4 * Matrix::Identity(7, 7)).inverse();
  EXPECT_NEAR((ev.curvature - P.diagonal()).norm(), 0.0, 1e-10);
  EXPECT_NEAR((ev.gradient - R * P).norm(), 0.0, 1e-10);
}

TEST(EnsembleEntropy, TranslationOfAllShapesChangesNothing) {
  const Matrix Y = randomMatrix(15, 6, 8);
  Matrix Yt = Y.colwise() + Vector::Constant(15, 3.0);
  EnsembleEntropyTerm a;
  ShapeSpaceEvaluation e1, e2;
  a.evaluate(Y, 0.1, e1);
  a.evaluate(Yt, 0.1, e2);
  EXPECT_NEAR(e1.energy, e2.energy, 1e-10);
}

TEST(EnsembleEntropy, RejectsNonPositiveAlpha) {
  EnsembleEntropyTerm term;
  ShapeSpaceEvaluation ev;
  EXPECT_THROW(term.evaluate(randomMatrix(4, 4, 1), 0.0, ev), InvalidArgument);
}

TEST(MeanEnergy, GradientMatchesFiniteDifferencesAndPullsToMean) {
  MeanEnergyTerm term;
  const Matrix Y = randomMatrix(12, 5, 9);
  checkGradient(term, Y, 0.0, 1e-6);
  ShapeSpaceEvaluation ev;
  term.evaluate(Y, 0.0, ev);
  EXPECT_NEAR((ev.gradient - (Y.colwise() - Y.rowwise().mean())).norm(), 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(ev.curvature.minCoeff(), 1.0);
}

namespace {
// A model that is not the mean: residuals from a fixed plane through the origin (for the hook).
class ZeroModel final : public ShapeModel {
public:
  std::string name() const override { return "zero"; }
  void residuals(const Matrix& Y, Matrix& R) override { R = Y; ++fits; }
  int fits = 0;
};
}  // namespace

TEST(ShapeModelHook, ModelIsRefittedOnEveryEvaluation) {
  auto model = std::make_shared<ZeroModel>();
  EnsembleEntropyTerm term(model);
  ShapeSpaceEvaluation ev;
  const Matrix Y = randomMatrix(10, 4, 2);
  term.evaluate(Y, 1.0, ev);
  term.evaluate(Y, 1.0, ev);
  EXPECT_EQ(model->fits, 2);
  // with a fixed model the gradient is exact for the residual energy
  checkGradient(term, Y, 0.7, 1e-6);
}

TEST(DeterministicProducts, EqualPlainProducts) {
  const Matrix A = randomMatrix(40, 37, 1), B = randomMatrix(40, 21, 2), C = randomMatrix(37, 50, 3);
  EXPECT_NEAR((deterministicTransposeProduct(A, B) - A.transpose() * B).norm(), 0.0, 1e-12);
  EXPECT_NEAR((deterministicProduct(A, C) - A * C).norm(), 0.0, 1e-12);
}

TEST(Regularization, StartsAtStartAndReachesEnd) {
  for (int k : {1, 2, 3, 7}) {
    const int T = 100;
    EXPECT_DOUBLE_EQ(regularizationAt(0, T, k, 1000.0, 1.0), 1000.0) << k;
    EXPECT_NEAR(regularizationAt(T - 1, T, k, 1000.0, 1.0), 1.0, 1e-12) << k;
    // piecewise constant over blocks of k, monotone
    for (int t = 1; t < T; ++t) {
      EXPECT_LE(regularizationAt(t, T, k, 1000.0, 1.0), regularizationAt(t - 1, T, k, 1000.0, 1.0));
      if (t % k) {
        EXPECT_DOUBLE_EQ(regularizationAt(t, T, k, 1000.0, 1.0), regularizationAt(t - 1, T, k, 1000.0, 1.0));
      }
    }
  }
  // geometric: the midpoint of a k=1 schedule over 101 iterations is sqrt(start*end)
  EXPECT_NEAR(regularizationAt(50, 101, 1, 100.0, 1.0), 10.0, 1e-12);
}
