#pragma once
// F-distribution quantiles, used to turn a chosen p-value into the target R^2 of a regression
// cohort (dissertation Chapter 3): T = (R^2/(m-1)) / ((1-R^2)/(n-m)) follows F(m-1, n-m) under
// the null. The CDF comes from Statistics (regularized incomplete beta by continued fraction).

namespace pssm::generate {

/// P(F <= f) for F ~ F(d1, d2).
double fCdf(double f, double d1, double d2);

/// The value f with P(F <= f) = q, q in (0, 1): bisection on the beta variable x = d1 f / (d1 f + d2)
/// in (0, 1) until its bracket is below 1e-15 relative width (at most 200 halvings), f = d2 x / (d1 (1 - x)).
double fQuantile(double q, double d1, double d2);

/// The coefficient of determination whose F statistic with (m-1, n-m) degrees of freedom has
/// upper-tail probability pValue: T = fQuantile(1-p, m-1, n-m), R^2 = T(m-1) / (T(m-1) + n-m).
double targetR2ForPValue(double pValue, int n, int m = 2);

}  // namespace pssm::generate
