#include <gtest/gtest.h>

#include "SyntheticData.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/ParallelAnalysis.h"

using namespace pssm;

TEST(ParallelAnalysis, FindsThePlantedNumberOfModes) {
  // D = 150, N = 40, noise variance 1 per coordinate. Pure-noise covariance eigenvalues reach about
  // D/(N-1) (1 + sqrt(N/D))^2 ~ 9; the planted modes (variance 144, 100, 64, 49) stand well above
  // the permuted-data thresholds (which absorb their variance as noise: ~20).
  const Matrix U = test::randomOrthonormal(150, 4, 8);
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const Matrix X = test::plantedCohort(U, Eigen::Vector4d(12, 10, 8, 7), 40, 1.0, seed);
    const ParallelAnalysisResult r = parallelAnalysis(X, {100, 95, seed});
    EXPECT_EQ(r.retainedModes, 4) << "seed " << seed;
    ASSERT_EQ(r.observed.size(), 39);
    ASSERT_EQ(r.threshold.size(), 39);
    EXPECT_GT(r.observed(3), r.threshold(3));
    EXPECT_LT(r.observed(4), r.threshold(4));
  }
}

TEST(ParallelAnalysis, DeterministicAndValidated) {
  const Matrix X = test::gaussianMatrix(30, 10, 1.0, 3);
  const auto a = parallelAnalysis(X, {50, 95, 7});
  const auto b = parallelAnalysis(X, {50, 95, 7});
  EXPECT_EQ(a.threshold, b.threshold);
  EXPECT_THROW(parallelAnalysis(X.leftCols(2)), InvalidArgument);
  EXPECT_THROW(parallelAnalysis(X, {0, 95, 1}), InvalidArgument);
  EXPECT_THROW(parallelAnalysis(X, {10, 0, 1}), InvalidArgument);
}

TEST(Percentile, LinearInterpolation) {
  EXPECT_DOUBLE_EQ(percentileOf({4, 1, 3, 2, 5}, 50), 3.0);
  EXPECT_DOUBLE_EQ(percentileOf({1, 2, 3, 4}, 95), 3.85);  // position 3 * 0.95 = 2.85
  EXPECT_DOUBLE_EQ(percentileOf({7}, 95), 7.0);
  EXPECT_DOUBLE_EQ(percentileOf({1, 2}, 100), 2.0);
}
