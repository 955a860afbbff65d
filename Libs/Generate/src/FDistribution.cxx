#include "pssm/Generate/FDistribution.h"

#include <cmath>

#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/Distributions.h"

namespace pssm::generate {

double fCdf(double f, double d1, double d2) {
  if (!(d1 > 0) || !(d2 > 0)) throw InvalidArgument("fCdf: degrees of freedom must be positive");
  if (f <= 0) return 0.0;
  if (std::isinf(f)) return 1.0;
  return regularizedIncompleteBeta(0.5 * d1, 0.5 * d2, d1 * f / (d1 * f + d2));
}

double fQuantile(double q, double d1, double d2) {
  if (!(q > 0) || !(q < 1)) throw InvalidArgument("fQuantile: probability must be in (0, 1)");
  if (!(d1 > 0) || !(d2 > 0)) throw InvalidArgument("fQuantile: degrees of freedom must be positive");
  // I_x(d1/2, d2/2) is increasing in x: bisect for I_x = q.
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (regularizedIncompleteBeta(0.5 * d1, 0.5 * d2, mid) < q) lo = mid;
    else hi = mid;
  }
  const double x = 0.5 * (lo + hi);
  return d2 * x / (d1 * (1.0 - x));
}

double targetR2ForPValue(double pValue, int n, int m) {
  if (!(pValue > 0) || !(pValue < 1)) throw InvalidArgument("targetR2ForPValue: p-value must be in (0, 1)");
  if (m < 2 || n <= m) throw InvalidArgument("targetR2ForPValue: need m >= 2 parameters and n > m observations");
  const double d1 = m - 1, d2 = n - m;
  const double T = fQuantile(1.0 - pValue, d1, d2);
  return T * d1 / (T * d1 + d2);
}

}  // namespace pssm::generate
