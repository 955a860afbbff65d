#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "SyntheticData.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/PCA.h"

using namespace pssm;

TEST(PCA, RecoversPlantedModesWithinOneDegree) {
  // 100 particles in 3D, 60 shapes, three planted modes (sd 10, 5, 3) plus isotropic noise of sd
  // 0.01. The planted scores are made exactly uncorrelated with sample variance sd^2, so each
  // mode (not only the subspace) is determined; the noise tilts the subspace by about
  // 0.01 sqrt(D) / (3 sqrt(N)) rad ~ 0.4 degree.
  const Eigen::Index D = 300, N = 60;
  const Matrix U = test::randomOrthonormal(D, 3, 101);
  Matrix Z = test::gaussianMatrix(3, N, 1.0, 202);
  Z = (Z.colwise() - Z.rowwise().mean()).eval();
  const Matrix Q = Eigen::HouseholderQR<Matrix>(Z.transpose()).householderQ() * Matrix::Identity(N, 3);
  Z = std::sqrt(double(N - 1)) * Q.transpose();
  const Vector mean = test::gaussianMatrix(D, 1, 20.0, 5).col(0);
  const Matrix X = (U * Eigen::Vector3d(10, 5, 3).asDiagonal() * Z + test::gaussianMatrix(D, N, 0.01, 203)).colwise() +
                   mean;
  const PcaResult pca = computePca(X);
  ASSERT_GE(pca.eigenvalues.size(), 3);
  const double angle = largestPrincipalAngle(pca.modes.leftCols(3), U);
  EXPECT_LT(angle * 180.0 / M_PI, 1.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(std::abs(pca.modes.col(k).dot(U.col(k))), std::cos(1.0 * M_PI / 180.0)) << "mode " << k;
    EXPECT_NEAR(pca.eigenvalues(k), std::pow(Eigen::Vector3d(10, 5, 3)(k), 2), 0.01 * std::pow(Eigen::Vector3d(10, 5, 3)(k), 2));
  }
  // The fourth eigenvalue is at the noise level (about D/(N-1) (1 + sqrt(N/D))^2 * 1e-4).
  EXPECT_LT(pca.eigenvalues(3), 20 * 0.01 * 0.01);
}

TEST(PCA, EigenvaluesAreSquaredSingularValuesOverNMinusOneAndScoresReconstruct) {
  const Matrix X = test::gaussianMatrix(60, 9, 2.0, 9);
  const PcaResult pca = computePca(X);
  const Matrix Y = X.colwise() - X.rowwise().mean();
  Eigen::JacobiSVD<Matrix> svd(Y);
  ASSERT_EQ(pca.eigenvalues.size(), 8);
  for (int i = 0; i < 8; ++i)
    EXPECT_NEAR(pca.eigenvalues(i), svd.singularValues()(i) * svd.singularValues()(i) / 8.0, 1e-10 * pca.eigenvalues(0));
  for (int i = 0; i + 1 < 8; ++i) EXPECT_GE(pca.eigenvalues(i), pca.eigenvalues(i + 1));
  EXPECT_NEAR((pca.modes.transpose() * pca.modes - Matrix::Identity(8, 8)).norm(), 0.0, 1e-12);
  // Nine shapes span 8 centred dimensions: all modes reconstruct every shape.
  const Matrix rec = (pca.modes * pca.scores.transpose()).colwise() + pca.mean;
  EXPECT_NEAR((rec - X).norm(), 0.0, 1e-10);
  EXPECT_NEAR(pca.totalVariance, Y.squaredNorm() / 8.0, 1e-10);
}

TEST(PCA, PrimalPathWhenFewCoordinates) {
  const Matrix X = test::gaussianMatrix(4, 50, 1.0, 12);
  const PcaResult pca = computePca(X);
  const Matrix Y = X.colwise() - X.rowwise().mean();
  Eigen::JacobiSVD<Matrix> svd(Y);
  ASSERT_EQ(pca.eigenvalues.size(), 4);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(pca.eigenvalues(i), svd.singularValues()(i) * svd.singularValues()(i) / 49.0, 1e-12);
  EXPECT_NEAR((covarianceEigenvalues(X) - pca.eigenvalues).norm(), 0.0, 1e-12);
}

TEST(PCA, IdenticalShapesGiveNoModesAndBadInputThrows) {
  Matrix X = Matrix::Constant(12, 5, 3.0);
  const PcaResult pca = computePca(X);
  EXPECT_EQ(pca.eigenvalues.size(), 0);
  EXPECT_EQ(pca.modes.cols(), 0);
  EXPECT_EQ(pca.totalVariance, 0.0);
  EXPECT_THROW(computePca(Matrix::Zero(6, 1)), InvalidArgument);
  X(2, 2) = std::nan("");
  EXPECT_THROW(computePca(X), InvalidArgument);
}

TEST(PCA, PrincipalAngleKnownValue) {
  Matrix A = Matrix::Zero(3, 1), B = Matrix::Zero(3, 1);
  A(0, 0) = 1;
  B(0, 0) = std::cos(0.3);
  B(1, 0) = std::sin(0.3);
  EXPECT_NEAR(largestPrincipalAngle(A, B), 0.3, 1e-12);
  EXPECT_NEAR(largestPrincipalAngle(A, 5.0 * A), 0.0, 1e-7);
}
