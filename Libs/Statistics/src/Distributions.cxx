#include "pssm/Statistics/Distributions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

// Continued fraction for I_x(a,b) (Numerical-analysis standard form, evaluated by modified
// Lentz): I_x(a,b) = x^a (1-x)^b / (a B(a,b)) * 1/(1+ d1/(1+ d2/(1+ ...))).
double betaContinuedFraction(double a, double b, double x) {
  const double tiny = 1e-300;
  const double eps = 1e-16;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    // even step: d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m))
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + num * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    // odd step: d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1))
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + num * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < eps) return h;
  }
  throw NumericalError("regularizedIncompleteBeta: continued fraction did not converge for a=" +
                       std::to_string(a) + " b=" + std::to_string(b) + " x=" + std::to_string(x));
}

}  // namespace

double regularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0) || !(b > 0) || !std::isfinite(a) || !std::isfinite(b) || !(x >= 0 && x <= 1))
    throw InvalidArgument("regularizedIncompleteBeta: need a > 0, b > 0 and 0 <= x <= 1 (a=" + std::to_string(a) +
                          " b=" + std::to_string(b) + " x=" + std::to_string(x) + ")");
  if (x == 0) return 0;
  if (x == 1) return 1;
  const double logFront =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(logFront);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * betaContinuedFraction(a, b, x) / a;
  return 1.0 - front * betaContinuedFraction(b, a, 1.0 - x) / b;
}

double fDistributionUpperTail(double f, double d1, double d2) {
  if (!(d1 > 0) || !(d2 > 0)) throw InvalidArgument("fDistributionUpperTail: degrees of freedom must be positive");
  if (!(f > 0)) return 1.0;
  if (std::isinf(f)) return 0.0;
  // P(F >= f) = I_{d2/(d2 + d1 f)}(d2/2, d1/2)
  return regularizedIncompleteBeta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * f));
}

double kolmogorovUpperTail(double t) {
  if (!(t > 0)) return 1.0;
  if (t < 1.18) {
    // Small t: the theta-function form converges fast,
    // P(K <= t) = sqrt(2 pi)/t * sum_{k>=1} exp(-(2k-1)^2 pi^2 / (8 t^2)).
    const double pi = 3.14159265358979323846;
    double sum = 0;
    for (int k = 1; k <= 20; ++k) {
      const double j = 2.0 * k - 1.0;
      sum += std::exp(-j * j * pi * pi / (8.0 * t * t));
    }
    return 1.0 - std::sqrt(2.0 * pi) / t * sum;
  }
  // P(K > t) = 2 sum_{k>=1} (-1)^{k-1} exp(-2 k^2 t^2)
  double sum = 0;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * t * t);
    sum += (k % 2 ? term : -term);
    if (term < 1e-18) break;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

double ksStatisticUniform(std::vector<double> values) {
  if (values.empty()) throw InvalidArgument("ksStatisticUniform: no values");
  std::sort(values.begin(), values.end());
  const double n = double(values.size());
  double d = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double u = std::clamp(values[i], 0.0, 1.0);
    d = std::max({d, (double(i) + 1.0) / n - u, u - double(i) / n});
  }
  return d;
}

}  // namespace pssm
