// Slow: permutation and F p-values are uniform under the null (Kolmogorov-Smirnov over 500 null
// data sets).
#include <gtest/gtest.h>

#include <cmath>

#include "SyntheticData.h"
#include "pssm/Statistics/Distributions.h"
#include "pssm/Statistics/Hotelling.h"

using namespace pssm;

TEST(PermutationNull, HotellingPValuesAreUniformUnderTheNull) {
  const int datasets = 500, n = 16, p = 3, P = 199;
  std::vector<int> group(n, 0);
  for (int i = n / 2; i < n; ++i) group[std::size_t(i)] = 1;
  std::vector<double> permP, fP;
  for (int s = 0; s < datasets; ++s) {
    const Matrix X = test::gaussianMatrix(p, n, 1.0, 1000 + std::uint64_t(s));
    permP.push_back(hotellingPermutationPValue(X, group, {P, 50000 + std::uint64_t(s)}));
    fP.push_back(hotellingTwoSample(X, group).pValue);
  }
  // Permutation p-values live on the grid k/(P+1); compare with the uniform law and allow the
  // grid's half-step in the statistic.
  const double dPerm = ksStatisticUniform(permP);
  const double dF = ksStatisticUniform(fP);
  const double sq = std::sqrt(double(datasets));
  EXPECT_GT(kolmogorovUpperTail(sq * std::max(0.0, dPerm - 0.5 / (P + 1))), 0.01) << "D = " << dPerm;
  EXPECT_GT(kolmogorovUpperTail(sq * dF), 0.01) << "D = " << dF;
  // And the two agree closely data set by data set (normal data: the F test is exact).
  double meanAbs = 0;
  for (int s = 0; s < datasets; ++s) meanAbs += std::abs(permP[std::size_t(s)] - fP[std::size_t(s)]);
  EXPECT_LT(meanAbs / datasets, 0.05);
}

TEST(PermutationNull, HasPowerUnderAShift) {
  const int n = 16;
  std::vector<int> group(n, 0);
  for (int i = n / 2; i < n; ++i) group[std::size_t(i)] = 1;
  int rejected = 0;
  for (int s = 0; s < 50; ++s) {
    Matrix X = test::gaussianMatrix(3, n, 1.0, 7000 + std::uint64_t(s));
    for (int i = n / 2; i < n; ++i) X(0, i) += 2.0;
    rejected += hotellingPermutationPValue(X, group, {199, std::uint64_t(s)}) < 0.05;
  }
  EXPECT_GT(rejected, 35);
}
