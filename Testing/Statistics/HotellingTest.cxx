#include <gtest/gtest.h>

#include <cmath>

#include "SyntheticData.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/Hotelling.h"

using namespace pssm;

namespace {
// The hand-worked example (2 variables, 3 + 3 observations):
//   A: (1,1) (3,1) (2,4)   mean (2,2), deviations (-1,-1) (1,-1) (0,2): S_A = [[2,0],[0,6]]
//   B: (4,3) (6,3) (5,6)   = A + (3,2): mean (5,4), S_B = [[2,0],[0,6]]
//   W = (S_A + S_B) / (3 + 3 - 2) = [[1,0],[0,3]],  d = mean_B - mean_A = (3, 2)
//   d^T W^-1 d = 9/1 + 4/3 = 31/3,  T^2 = (3*3/6) * 31/3 = 15.5
//   F = (n - p - 1) / (p (n - 2)) T^2 = 3/8 * 15.5 = 5.8125 with df (2, 3)
//   For df1 = 2, P(F >= f) = (1 + 2f/df2)^(-df2/2) = 4.875^(-1.5) = 0.09290478228878735
//   LDA direction: W^-1 d = (3, 2/3), normalised.
Matrix handData() {
  Matrix X(2, 6);
  X << 1, 3, 2, 4, 6, 5,  //
      1, 1, 4, 3, 3, 6;
  return X;
}
const std::vector<int> kHandGroups = {0, 0, 0, 1, 1, 1};
}  // namespace

TEST(Hotelling, HandWorkedExample) {
  const HotellingResult r = hotellingTwoSample(handData(), kHandGroups);
  EXPECT_EQ(r.nA, 3);
  EXPECT_EQ(r.nB, 3);
  EXPECT_NEAR(r.t2, 15.5, 1e-9);
  EXPECT_NEAR(r.f, 5.8125, 1e-9);
  EXPECT_EQ(r.df1, 2);
  EXPECT_EQ(r.df2, 3);
  EXPECT_NEAR(r.pValue, 0.09290478228878735, 1e-9);
  const Vector w = ldaDirection(handData(), kHandGroups);
  const Vector expected = Vector2(3.0, 2.0 / 3.0).normalized();
  EXPECT_NEAR((w - expected).norm(), 0.0, 1e-12);
}

TEST(Hotelling, WhitenedFormMatchesDirectStatistic) {
  // T^2 = c (n-2) q / (1 - c q) with q from the total scatter, for random labellings.
  const Matrix X = test::gaussianMatrix(4, 13, 1.0, 77);
  std::vector<int> g = {0, 1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0, 1};
  const WhitenedBlock block(X);
  for (int k = 0; k < 20; ++k) {
    const auto labels = permutedLabels(g, 5, k);
    int nB = 0;
    for (int l : labels) nB += l;
    const double c = double(13 - nB) * nB / 13.0;
    const double q = block.q(labels);
    EXPECT_NEAR(c * 11.0 * q / (1 - c * q), hotellingT2(X, labels), 1e-9 * hotellingT2(X, labels));
  }
}

TEST(Hotelling, PermutationPValueMatchesExhaustiveEnumeration) {
  // All C(6,3) = 20 splits of the hand data enumerated: the exact permutation p-value is the
  // fraction of splits whose T^2 reaches the observed one (the observed split and its mirror
  // among them); the Monte Carlo p-value with many permutations must approach it.
  const Matrix X = handData();
  const double observed = hotellingT2(X, kHandGroups);
  int atLeast = 0, total = 0;
  for (int mask = 0; mask < 64; ++mask) {
    if (__builtin_popcount(unsigned(mask)) != 3) continue;
    std::vector<int> g(6);
    for (int i = 0; i < 6; ++i) g[std::size_t(i)] = (mask >> i) & 1;
    ++total;
    if (hotellingT2(X, g) >= observed * (1 - 1e-10)) ++atLeast;
  }
  ASSERT_EQ(total, 20);
  const double exact = double(atLeast) / total;
  const double p = hotellingPermutationPValue(X, kHandGroups, {20000, 3});
  EXPECT_NEAR(p, exact, 0.01);
  EXPECT_EQ(permutationPValue(0, 999), 0.001);
  EXPECT_EQ(permutationPValue(999, 999), 1.0);
}

TEST(Hotelling, DeterministicAndSeedDependent) {
  const Matrix X = test::gaussianMatrix(3, 16, 1.0, 4);
  std::vector<int> g(16, 0);
  for (int i = 8; i < 16; ++i) g[std::size_t(i)] = 1;
  const double a = hotellingPermutationPValue(X, g, {499, 10});
  const double b = hotellingPermutationPValue(X, g, {499, 10});
  EXPECT_EQ(a, b);
  EXPECT_NE(permutedLabels(g, 10, 0), permutedLabels(g, 11, 0));
}

TEST(Hotelling, ClearErrorsAndDegenerateCases) {
  const Matrix X = handData();
  EXPECT_THROW(hotellingTwoSample(X, {0, 0, 0, 1, 1}), InvalidArgument);
  EXPECT_THROW(hotellingTwoSample(X, {0, 0, 0, 0, 0, 1}), InvalidArgument);  // group of one
  EXPECT_THROW(hotellingTwoSample(X, {0, 0, 0, 1, 1, 2}), InvalidArgument);
  EXPECT_THROW(hotellingTwoSample(Matrix::Zero(5, 6), kHandGroups), InvalidArgument);  // p > n - 2
  // No spread at all: statistic 0, p-value 1, no NaN.
  const Matrix Z = Matrix::Zero(2, 6);
  const HotellingResult r = hotellingTwoSample(Z, kHandGroups);
  EXPECT_EQ(r.t2, 0.0);
  EXPECT_EQ(r.pValue, 1.0);
  EXPECT_EQ(hotellingPermutationPValue(Z, kHandGroups, {99, 1}), 1.0);
  EXPECT_EQ(ldaDirection(Z, kHandGroups).norm(), 0.0);
}
