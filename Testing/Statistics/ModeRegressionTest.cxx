#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "SyntheticData.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/ModeRegression.h"

using namespace pssm;

namespace {

// Two orthogonal centred directions of variance 20/3 and 4/3 (scatter 20 and 4), n = 4.
Matrix handCase() {
  Matrix Y(2, 4);
  Y << -3, -1, 1, 3,  //
      1, -1, -1, 1;
  return Y.array() + 5.0;  // any offset: the scores are centred
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST(ModeRegression, HandComputedSmallCase) {
  const Vector t = Eigen::Vector4d(0, 1, 2, 4);
  // t - mean = (-1.75, -0.75, 0.25, 2.25), sum of squares 8.75; first scores (-3, -1, 1, 3) up to sign:
  // s.tc = 13, SS_reg = 169 / 8.75, SS_tot = 20: R^2 = 169/175, F = 2 R^2 / (1 - R^2) = 169/3.
  const ModeRegressionResult one = modeRegression(handCase(), t, 1);
  EXPECT_EQ(one.modes, 1);
  EXPECT_NEAR(one.rSquared, 169.0 / 175.0, 1e-14);
  EXPECT_NEAR(one.fStatistic, 169.0 / 3.0, 1e-11);
  // F(1, 2) is the square of Student's t with 2 d.o.f.: P(F >= f) = 1 - sqrt(f / (f + 2)) = 1 - sqrt(R^2).
  EXPECT_NEAR(one.pParametric, 1.0 - 13.0 / std::sqrt(175.0), 1e-12);
  EXPECT_NEAR(std::abs(one.slope(0)), 13.0 / 8.75, 1e-13);
  EXPECT_NEAR(std::abs(one.scores(3, 0)), 3.0, 1e-13);
  // Second scores (1, -1, -1, 1): s.tc = 1, SS_tot = 4; pooled R^2 = (170 / 8.75) / 24 = 17/21, F = 8.5.
  const ModeRegressionResult two = modeRegression(handCase(), t, 2);
  EXPECT_EQ(two.modes, 2);
  EXPECT_NEAR(two.rSquared, 17.0 / 21.0, 1e-14);
  EXPECT_NEAR(two.fStatistic, 8.5, 1e-12);
  EXPECT_NEAR(two.pParametric, 1.0 - std::sqrt(17.0 / 21.0), 1e-12);
  EXPECT_NEAR(modeRegressionF(handCase(), t, 2), 8.5, 1e-12);
  // More modes than the rank (2): the rank is used.
  EXPECT_EQ(modeRegression(handCase(), t, 5).modes, 2);
  EXPECT_NEAR(modeRegression(handCase(), t, 5).rSquared, 17.0 / 21.0, 1e-14);
}

TEST(ModeRegression, ScoresExactlyLinearInTGiveRSquaredOne) {
  const Eigen::Index D = 30, n = 9;
  const Vector a = test::gaussianMatrix(D, 1, 3.0, 11).col(0);
  const Vector b = test::gaussianMatrix(D, 1, 1.0, 12).col(0);
  Vector t(n);
  for (Eigen::Index i = 0; i < n; ++i) t(i) = 0.3 * double(i * i) - 1.0;  // uneven spacing
  const Matrix Y = a * Eigen::RowVectorXd::Ones(n) + b * t.transpose();
  const ModeRegressionResult r = modeRegression(Y, t, 2);
  EXPECT_EQ(r.modes, 1);  // rank 1
  EXPECT_NEAR(r.rSquared, 1.0, 1e-12);
  EXPECT_GT(r.fStatistic, 1e10);
  EXPECT_LT(r.pParametric, 1e-9);
  // |slope of the score| = |b| (the mode is b / |b|)
  EXPECT_NEAR(std::abs(r.slope(0)), b.norm(), 1e-10 * b.norm());
}

TEST(ModeRegression, InvariantToRotationAndTranslationOfEveryShape) {
  const int particles = 20, n = 12;
  Matrix Y = test::gaussianMatrix(3 * particles, n, 1.0, 21);
  Vector t(n);
  for (int i = 0; i < n; ++i) t(i) = double(i % 5) + 0.1 * i;
  Y += test::gaussianMatrix(3 * particles, 1, 1.0, 22).col(0) * t.transpose();  // a trend
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(4, -2, 9);
  Matrix Z(Y.rows(), Y.cols());
  for (int s = 0; s < n; ++s)
    for (int j = 0; j < particles; ++j) Z.block<3, 1>(3 * j, s) = Q * Y.block<3, 1>(3 * j, s) + shift;
  for (int m : {1, 2, 3}) {
    const ModeRegressionResult a = modeRegression(Y, t, m), b = modeRegression(Z, t, m);
    EXPECT_EQ(a.modes, m);
    EXPECT_NEAR(a.rSquared, b.rSquared, 1e-12) << m;
    EXPECT_NEAR(a.fStatistic, b.fStatistic, 1e-9 * a.fStatistic) << m;
    EXPECT_NEAR(a.pParametric, b.pParametric, 1e-12) << m;
  }
}

TEST(ModeRegression, PermutationTestCountsPermutedStatistics) {
  const int n = 15;
  Vector t(n);
  for (int i = 0; i < n; ++i) t(i) = double(i);
  // weak trend in noise: a p-value strictly between the extremes
  Matrix Y = test::gaussianMatrix(40, n, 1.0, 31) + 0.02 * test::gaussianMatrix(40, 1, 1.0, 32).col(0) * t.transpose();
  const ModeRegressionResult fit = modeRegression(Y, t, 2);
  const PermutationOptions options{499, 7};
  const ModePermutationTest p = modeRegressionPermutationTest(fit, t, options);
  // Known answer by a direct loop over the same permutations.
  std::vector<int> index(n);
  std::iota(index.begin(), index.end(), 0);
  int exceed = 0;
  double lo = 1e308, hi = 0;
  for (int k = 0; k < options.permutations; ++k) {
    const auto perm = permutedLabels(index, options.seed, k);
    Vector tk(n);
    for (int i = 0; i < n; ++i) tk(i) = t(perm[std::size_t(i)]);
    const double f = scoreRegressionF(fit.scores, tk);
    exceed += f >= fit.fStatistic * (1 - 1e-10);
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  EXPECT_EQ(p.exceed, exceed);
  EXPECT_EQ(p.permutations, 499);
  EXPECT_DOUBLE_EQ(p.pValue, double(exceed + 1) / 500.0);
  EXPECT_DOUBLE_EQ(p.nullMin, lo);
  EXPECT_DOUBLE_EQ(p.nullMax, hi);
  EXPECT_GT(p.exceed, 0);
  EXPECT_LT(p.exceed, 499);
  // Permuting with a fixed t is the same statistic as modeRegression on the permuted t.
  const auto perm0 = permutedLabels(index, options.seed, 0);
  Vector t0(n);
  for (int i = 0; i < n; ++i) t0(i) = t(perm0[std::size_t(i)]);
  EXPECT_NEAR(scoreRegressionF(fit.scores, t0), modeRegressionF(Y, t0, 2), 1e-10 * modeRegressionF(Y, t0, 2));
  // A strong trend: no permutation reaches it.
  const Matrix strong = test::gaussianMatrix(40, n, 0.1, 33) + test::gaussianMatrix(40, 1, 1.0, 34).col(0) * t.transpose();
  const ModePermutationTest ps = modeRegressionPermutationTest(modeRegression(strong, t, 2), t, options);
  EXPECT_EQ(ps.exceed, 0);
  EXPECT_DOUBLE_EQ(ps.pValue, 1.0 / 500.0);
}

TEST(ModeRegression, ClearMessagesForBadInput) {
  const Vector t = Eigen::Vector4d(0, 1, 2, 4);
  EXPECT_EQ(messageOf([&] { modeRegression(handCase(), t, 0); }), "modeRegression: modes must be >= 1, got 0");
  EXPECT_EQ(messageOf([&] { modeRegression(handCase(), Eigen::Vector3d(0, 1, 2), 2); }),
            "modeRegression: 3 values of the explanatory variable for 4 shapes");
  EXPECT_EQ(messageOf([&] { modeRegression(handCase().leftCols(2), Eigen::Vector2d(0, 1), 2); }),
            "modeRegression: need at least 3 shapes, got 2");
  EXPECT_EQ(messageOf([&] { modeRegression(handCase(), Eigen::Vector4d(2.5, 2.5, 2.5, 2.5), 2); }),
            "modeRegression: the explanatory variable is constant (all 4 values are 2.5); the slope is not "
            "identifiable");
  EXPECT_EQ(messageOf([&] { modeRegression(handCase(), Eigen::Vector4d(0, 1, NAN, 3), 2); }),
            "modeRegression: the explanatory variable has a non-finite value");
  Matrix bad = handCase();
  bad(1, 2) = INFINITY;
  EXPECT_EQ(messageOf([&] { modeRegression(bad, t, 2); }), "modeRegression: the shape matrix has a non-finite entry");
  EXPECT_EQ(messageOf([&] { modeRegression(Matrix::Ones(3, 4), t, 2); }),
            "modeRegression: all 4 shapes are identical (no PCA mode)");
  const ModeRegressionResult fit = modeRegression(handCase(), t, 2);
  EXPECT_EQ(messageOf([&] { modeRegressionPermutationTest(fit, t, {0, 1}); }),
            "modeRegressionPermutationTest: permutations must be >= 1, got 0");
}
