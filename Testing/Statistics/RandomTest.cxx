#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pssm/Statistics/Random.h"

using namespace pssm;

TEST(Random, SameSeedSameSequenceAndEngineIsMt19937_64) {
  Random a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  // The standard fixes mt19937_64's 10000th output for the default seed.
  Random d(5489u);
  std::uint64_t v = 0;
  for (int i = 0; i < 10000; ++i) v = d.next();
  EXPECT_EQ(v, 9981545732273789042ULL);
}

TEST(Random, UniformIntCoversRangeEvenly) {
  Random r(7);
  const int n = 7, draws = 70000;
  std::vector<int> counts(n, 0);
  for (int i = 0; i < draws; ++i) {
    const auto k = r.uniformInt(n);
    ASSERT_LT(k, std::uint64_t(n));
    ++counts[k];
  }
  double chi2 = 0;
  for (int c : counts) chi2 += (c - draws / double(n)) * (c - draws / double(n)) / (draws / double(n));
  EXPECT_LT(chi2, 22.46);  // chi-square(6) 99.9% point
  EXPECT_EQ(r.uniformInt(1), 0u);
}

TEST(Random, NormalHasUnitMoments) {
  Random r(3);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(s2 / n, 1.0, 5 * std::sqrt(2.0 / n));
}

TEST(Random, ShuffleIsAPermutationAndUniformOnThree) {
  Random r(11);
  std::vector<int> counts(6, 0);
  const int trials = 60000;
  for (int t = 0; t < trials; ++t) {
    const auto p = r.permutation(3);
    ASSERT_TRUE(std::is_permutation(p.begin(), p.end(), std::vector<int>{0, 1, 2}.begin()));
    ++counts[p[0] * 2 + (p[1] > p[2] ? 1 : 0)];
  }
  for (int c : counts) EXPECT_NEAR(c, trials / 6.0, 5 * std::sqrt(trials / 6.0));
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(1, 1));
  EXPECT_NE(deriveSeed(1, 0), deriveSeed(2, 0));
}
