#include <gtest/gtest.h>

#include <cmath>

#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/Distributions.h"

using namespace pssm;

namespace {
// I_x(a, b) for integer a, b: P(Binomial(a + b - 1, x) >= a).
double binomialTail(int a, int b, double x) {
  const int n = a + b - 1;
  double sum = 0;
  for (int j = a; j <= n; ++j) {
    const double logC = std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0);
    sum += std::exp(logC + j * std::log(x) + (n - j) * std::log1p(-x));
  }
  return sum;
}
}  // namespace

TEST(IncompleteBeta, MatchesBinomialTailForIntegerParameters) {
  for (int a : {1, 2, 3, 7, 15})
    for (int b : {1, 2, 5, 11})
      for (double x : {0.01, 0.2, 0.5, 0.73, 0.99}) {
        const double expected = binomialTail(a, b, x);
        EXPECT_NEAR(regularizedIncompleteBeta(a, b, x), expected, 1e-13 * std::max(1.0, expected))
            << "a=" << a << " b=" << b << " x=" << x;
      }
}

TEST(IncompleteBeta, ClosedFormsAndSymmetry) {
  // I_x(a, 1) = x^a, I_x(1, b) = 1 - (1 - x)^b, I_{1/2}(a, a) = 1/2 for any a.
  EXPECT_NEAR(regularizedIncompleteBeta(3.5, 1.0, 0.3), std::pow(0.3, 3.5), 1e-15);
  EXPECT_NEAR(regularizedIncompleteBeta(1.0, 2.25, 0.6), 1.0 - std::pow(0.4, 2.25), 1e-15);
  EXPECT_NEAR(regularizedIncompleteBeta(3.7, 3.7, 0.5), 0.5, 1e-14);
  EXPECT_NEAR(regularizedIncompleteBeta(0.5, 0.5, 0.5), 0.5, 1e-14);
  // I_x(1/2, 1/2) = (2/pi) asin(sqrt(x)) (arcsine distribution).
  EXPECT_NEAR(regularizedIncompleteBeta(0.5, 0.5, 0.2), 2.0 / M_PI * std::asin(std::sqrt(0.2)), 1e-14);
  EXPECT_NEAR(regularizedIncompleteBeta(2.3, 4.1, 0.35) + regularizedIncompleteBeta(4.1, 2.3, 0.65), 1.0, 1e-14);
  EXPECT_EQ(regularizedIncompleteBeta(2, 3, 0.0), 0.0);
  EXPECT_EQ(regularizedIncompleteBeta(2, 3, 1.0), 1.0);
  EXPECT_THROW(regularizedIncompleteBeta(0, 3, 0.5), InvalidArgument);
  EXPECT_THROW(regularizedIncompleteBeta(2, 3, 1.5), InvalidArgument);
}

TEST(FDistribution, KnownValues) {
  // d1 = 2: P(F >= f) = (1 + 2 f / d2)^(-d2 / 2).
  for (double d2 : {1.0, 3.0, 10.0, 57.0})
    for (double f : {0.1, 1.0, 5.8125, 40.0})
      EXPECT_NEAR(fDistributionUpperTail(f, 2, d2), std::pow(1 + 2 * f / d2, -d2 / 2), 1e-14);
  // F(1, 10) at t^2 with t = 2.228138851986 (the two-sided 5% point of Student's t, 10 df).
  const double t = 2.228138851986;
  EXPECT_NEAR(fDistributionUpperTail(t * t, 1, 10), 0.05, 1e-11);
  // F(1, 1) = Cauchy^2: P(F >= f) = 1 - (2/pi) atan(sqrt(f)).
  EXPECT_NEAR(fDistributionUpperTail(3.0, 1, 1), 1 - 2 / M_PI * std::atan(std::sqrt(3.0)), 1e-14);
  EXPECT_EQ(fDistributionUpperTail(0.0, 3, 4), 1.0);
  EXPECT_EQ(fDistributionUpperTail(-1.0, 3, 4), 1.0);
}

TEST(Kolmogorov, CriticalValuesAndContinuity) {
  EXPECT_NEAR(kolmogorovUpperTail(1.3580986), 0.05, 1e-6);  // asymptotic 5% point
  EXPECT_NEAR(kolmogorovUpperTail(1.6276236), 0.01, 1e-6);  // 1% point
  EXPECT_NEAR(kolmogorovUpperTail(1.18 - 1e-12), kolmogorovUpperTail(1.18), 1e-10);
  EXPECT_NEAR(ksStatisticUniform({0.1, 0.5, 0.9}), 1.0 / 3.0 - 0.1, 1e-15);
  EXPECT_NEAR(ksStatisticUniform({0.9, 0.95}), 0.9, 1e-15);
}
