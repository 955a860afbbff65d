#pragma once
// Distribution functions needed by the tests: the regularized incomplete beta function and the
// F, Kolmogorov and standard-normal tails built on it. Written here (not Boost) to keep the
// Statistics component plain Eigen + Common.

#include <vector>

namespace pssm {

/// I_x(a, b) = B(x; a, b) / B(a, b) for a, b > 0 and 0 <= x <= 1 (InvalidArgument otherwise).
/// Continued fraction (modified Lentz), using the symmetry I_x(a,b) = 1 - I_{1-x}(b,a) where
/// it converges faster; relative accuracy about 1e-14.
double regularizedIncompleteBeta(double a, double b, double x);

/// Upper tail P(F >= f) of the F(d1, d2) distribution, d1, d2 > 0; 1 for f <= 0.
double fDistributionUpperTail(double f, double d1, double d2);

/// Upper tail P(K >= t) of the Kolmogorov distribution (limit of sqrt(n) * D_n).
double kolmogorovUpperTail(double t);
/// One-sample Kolmogorov-Smirnov statistic D_n of `values` against the uniform distribution
/// on [0, 1].
double ksStatisticUniform(std::vector<double> values);

}  // namespace pssm
