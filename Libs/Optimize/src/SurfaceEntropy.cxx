#include "pssm/Optimize/SurfaceEntropy.h"

#include <cmath>

namespace pssm {

namespace {
struct Sums {
  double a = 0, b = 0, c = 0;
};
}  // namespace

template <unsigned D>
double SurfaceEntropy<D>::estimateSigma(const Point& x, const Neighbors& neighbors, double sigma0, int xKey) const {
  const double lo = options_.minSigma, hi = options_.maxSigma;
  double sigma = std::min(std::max(sigma0, lo), hi);
  // squared scaled distances, computed once
  std::vector<double> d2(neighbors.size());
  bool any = false;
  for (size_t j = 0; j < neighbors.size(); ++j) {
    const auto& nb = neighbors[j];
    const double d = nb.kappa * currentOffset(x, xKey, nb).norm();
    d2[j] = d * d;  // +infinity beyond the intrinsic range: exp(-inf) = 0, and skipped below
    any = any || (nb.weight > 0 && d > 0 && std::isfinite(d));
  }
  if (!any) return sigma;
  const double M = options_.kernelDimension;
  auto sums = [&](double s) {
    Sums r;
    const double inv = 1.0 / (2 * s * s);
    for (size_t j = 0; j < neighbors.size(); ++j) {
      const double w = neighbors[j].weight;
      if (w <= 0 || !std::isfinite(d2[j])) continue;
      const double e = w * std::exp(-d2[j] * inv);
      r.a += e;
      r.b += e * d2[j];
      r.c += e * d2[j] * d2[j];
    }
    return r;
  };
  for (int it = 0; it < options_.maxNewtonIterations; ++it) {
    Sums s = sums(sigma);
    double next;
    if (s.a < 1e-300) {
      next = 2 * sigma;  // every neighbour is far beyond the kernel: widen
    } else {
      const double s2 = sigma * sigma, s3 = s2 * sigma;
      const double f = s.b - M * s2 * s.a;
      const double fp = s.c / s3 - 2 * M * sigma * s.a - M * s.b / sigma;
      next = sigma - f / fp;
      // safeguard: stay within [sigma/2, 2 sigma] and move toward the root (f > 0: too small)
      const bool ok = std::isfinite(next) && fp < 0;
      if (f > 0) next = ok && next > sigma ? std::min(next, 2 * sigma) : 2 * sigma;
      else if (f < 0) next = ok && next < sigma ? std::max(next, 0.5 * sigma) : 0.5 * sigma;
      else next = sigma;
    }
    next = std::min(std::max(next, lo), hi);
    const bool done = std::abs(next / sigma - 1.0) <= options_.sigmaPrecision || next == lo || next == hi;
    sigma = next;
    if (done) break;
  }
  return sigma;
}

template <unsigned D>
typename SurfaceEntropy<D>::Evaluation SurfaceEntropy<D>::evaluate(const Point& x, const Neighbors& neighbors,
                                                                   double sigma, int xKey) const {
  Evaluation ev;
  const double inv = 1.0 / (2 * sigma * sigma);
  double a = 0, kappaSum = 0;
  int count = 0;
  Point g = Point::Zero();
  for (const auto& nb : neighbors) {
    kappaSum += nb.kappa;
    ++count;
    if (nb.weight <= 0) continue;
    const Point o = currentOffset(x, xKey, nb);
    if (!std::isfinite(o[0])) continue;  // beyond the intrinsic range: no interaction
    const double k = nb.kappa;
    const double e = nb.weight * k * std::exp(-k * k * o.squaredNorm() * inv);
    a += e;
    g += (e * k * k) * o;
  }
  const double denom = options_.densityEpsilon + a;
  ev.energy = std::log(denom);
  ev.gradient = -g / (sigma * sigma * denom);
  const double kappaMean = count ? kappaSum / count : 1.0;
  ev.maxStep = options_.maxMoveFactor * sigma / kappaMean;
  return ev;
}

template <unsigned D>
double SurfaceEntropy<D>::energy(const Point& x, const Neighbors& neighbors, double sigma, int xKey) const {
  const double inv = 1.0 / (2 * sigma * sigma);
  double a = 0;
  for (const auto& nb : neighbors) {
    if (nb.weight <= 0) continue;
    const double k = nb.kappa;
    const double o2 = offset(x, xKey, nb).squaredNorm();
    if (std::isfinite(o2)) a += nb.weight * k * std::exp(-k * k * o2 * inv);
  }
  return std::log(options_.densityEpsilon + a);
}

double curvatureScale(double mc, double rho, double lo, double hi) {
  if (rho == 0 || !(hi > lo)) return 1.0;
  return 1.0 + rho * std::min(1.0, std::max(0.0, (mc - lo) / (hi - lo)));
}

template class SurfaceEntropy<2>;
template class SurfaceEntropy<3>;

}  // namespace pssm
