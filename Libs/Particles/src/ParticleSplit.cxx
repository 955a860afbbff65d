// Splitting initialization of ParticleSystem (docs/algorithms/implicit-domain.md, "Splitting").
#include <cmath>
#include <random>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Particles/ParticleSystem.h"

namespace pssm {
namespace {

std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Uniform in (0, 1] from 53 random bits (never 0, so log() is finite).
double uniformOpen(std::mt19937_64& rng) {
  return (double(rng() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

/// A unit tangent at p for the raw direction dir; a fixed axis when dir is (nearly) normal.
template <unsigned D>
PointD<D> tangentDirection(const SurfaceDomain<D>& domain, const PointD<D>& p,
                           const PointD<D>& dir) {
  PointD<D> t = domain.projectToTangent(p, dir);
  if (t.norm() > 1e-3) return t.normalized();
  const PointD<D> n = domain.normal(p);
  int axis = 0;  // the coordinate axis most orthogonal to the normal
  for (unsigned a = 1; a < D; ++a)
    if (std::abs(n(a)) < std::abs(n(axis))) axis = int(a);
  return domain.projectToTangent(p, PointD<D>::Unit(axis)).normalized();
}

}  // namespace

template <unsigned D>
PointD<D> ParticleSystem<D>::splitDirection(std::uint64_t seed, int d, int newIndex) {
  std::mt19937_64 rng(splitmix(splitmix(seed) ^ splitmix(std::uint64_t(d) + 0x51ed27f1ULL) ^
                               splitmix(std::uint64_t(newIndex) << 20)));
  Point v;
  for (unsigned a = 0; a < D; a += 2) {  // Box-Muller pairs
    const double r = std::sqrt(-2.0 * std::log(uniformOpen(rng)));
    const double phi = 2.0 * M_PI * uniformOpen(rng);
    v(a) = r * std::cos(phi);
    if (a + 1 < D) v(a + 1) = r * std::sin(phi);
  }
  const double len = v.norm();
  return len > 0 ? Point(v / len) : Point(Point::UnitX());
}

template <unsigned D>
SplitReport ParticleSystem<D>::split(int d, int count, const SplitOptions& options) {
  if (d < 0 || d >= domainsPerShape_)
    throw InvalidArgument("split: domain type " + std::to_string(d) + " out of range");
  const int n = counts_[std::size_t(d)];
  if (count < 1 || count > n)
    throw InvalidArgument("split: cannot split " + std::to_string(count) + " of " +
                          std::to_string(n) + " particles of domain type " + std::to_string(d));
  if (!(options.offsetFactor > 0))
    throw InvalidArgument("split: offset factor must be positive");
  std::vector<Point> directions(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j)
    directions[std::size_t(j)] = splitDirection(options.seed, d, n + j);

  SplitReport report;
  report.added = count;
  for (int s = 0; s < numShapes_; ++s) {
    const int dom = domainIndex(s, d);
    checkDomain(dom);
    const SurfaceDomain<D>& domain = *domains_[std::size_t(dom)];
    const double eps = options.offsetFactor * domain.spacing();
    Positions& P = local_[std::size_t(dom)];
    P.conservativeResize(n + count, Eigen::NoChange);
    for (int j = 0; j < count; ++j) {
      const Point parent = P.row(j).transpose();
      const Point t = tangentDirection(domain, parent, directions[std::size_t(j)]);
      Point child = parent + eps * t;
      if (!isDomainFixed(dom)) {
        // +eps, +eps/2, ..., +eps/32, then the same backwards: the first valid projected position
        // wins (shorter offsets first keep the direction shared with the other shapes); anything
        // but the first try is a fallback.
        int used = -1;
        for (int k = 0; k < 12 && used < 0; ++k) {
          const double off = (k < 6 ? eps : -eps) * std::ldexp(1.0, -(k % 6));
          Point y;
          if (domain.tryProject(parent + off * t, y) && domain.isValid(y) && y != parent) {
            child = y;
            used = k;
          }
        }
        if (used < 0) child = domain.move(parent, eps * t).position;  // may stay at the parent
        if (used != 0) ++report.fallbacks;
      }
      P.row(n + j) = child.transpose();
    }
    fixed_[std::size_t(dom)].resize(std::size_t(n + count), 0);
    rebuildGrid(dom);
  }
  counts_[std::size_t(d)] = n + count;
  return report;
}

template SplitReport ParticleSystem<2>::split(int, int, const SplitOptions&);
template SplitReport ParticleSystem<3>::split(int, int, const SplitOptions&);
template PointD<2> ParticleSystem<2>::splitDirection(std::uint64_t, int, int);
template PointD<3> ParticleSystem<3>::splitDirection(std::uint64_t, int, int);

}  // namespace pssm
