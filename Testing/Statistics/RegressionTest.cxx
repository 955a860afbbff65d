#include <gtest/gtest.h>

#include "SyntheticData.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/Regression.h"

using namespace pssm;

TEST(ShapeRegression, RecoversPlantedSlopeAndIntercept) {
  const Eigen::Index D = 60, N = 25;
  const Vector a = test::gaussianMatrix(D, 1, 5.0, 1).col(0);
  const Vector b = test::gaussianMatrix(D, 1, 1.0, 2).col(0);
  Vector t(N);
  for (Eigen::Index i = 0; i < N; ++i) t(i) = 0.5 * double(i);
  Matrix Y = (a * Eigen::RowVectorXd::Ones(N) + b * t.transpose()) + test::gaussianMatrix(D, N, 0.01, 3);
  const RegressionResult r = shapeRegression(Y, t, {199, 1});
  EXPECT_LT((r.slope - b).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((r.intercept - a).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_GT(r.rSquared, 0.999);
  EXPECT_NEAR(r.fStatistic, r.rSquared / ((1 - r.rSquared) / double(N - 2)), 1e-9 * r.fStatistic);
  EXPECT_DOUBLE_EQ(r.permutationPValue, 1.0 / 200.0);  // no permutation fits as well
}

TEST(ShapeRegression, ExactLineAndNull) {
  // Two coordinates, y = (1 + 2t, -t): exact fit, R^2 = 1.
  Matrix Y(2, 4);
  Vector t = Eigen::Vector4d(0, 1, 2, 3);
  for (int i = 0; i < 4; ++i) {
    Y(0, i) = 1 + 2 * t(i);
    Y(1, i) = -t(i);
  }
  const RegressionResult r = shapeRegression(Y, t, {0, 1});
  EXPECT_NEAR(r.slope(0), 2.0, 1e-14);
  EXPECT_NEAR(r.slope(1), -1.0, 1e-14);
  EXPECT_NEAR(r.intercept(0), 1.0, 1e-14);
  EXPECT_NEAR(r.rSquared, 1.0, 1e-14);
  EXPECT_EQ(r.permutationPValue, 1.0);
  // Pure noise: the permutation p-value is not small.
  Vector t2(30);
  for (int i = 0; i < 30; ++i) t2(i) = i;
  const RegressionResult n = shapeRegression(test::gaussianMatrix(20, 30, 1.0, 8), t2, {199, 2});
  EXPECT_GT(n.permutationPValue, 0.01);
  EXPECT_THROW(shapeRegression(Y, Vector::Constant(4, 2.0), {0, 1}), InvalidArgument);
  EXPECT_THROW(shapeRegression(Y, Vector::Zero(3), {0, 1}), InvalidArgument);
}
