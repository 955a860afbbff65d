#pragma once
// Analytic distance transforms for the Particles tests.
#include <memory>
#include <random>

#include "pssm/Particles/ImplicitSurfaceDomain.h"

namespace pssm::test {

inline double uniform(std::mt19937_64& rng) {
  return double(rng() >> 11) * (1.0 / 9007199254740992.0);
}

/// Signed distance to a sphere (circle in 2D) of radius r about c, sampled on a cube grid of
/// n voxels per axis centred at c (spacing h).
template <unsigned D>
ScalarGrid<D> sphereGrid(const PointD<D>& c, double r, int n, double h) {
  std::array<int, D> size;
  size.fill(n);
  const PointD<D> origin = c - PointD<D>::Constant(0.5 * (n - 1) * h);
  return ScalarGrid<D>::sample(size, PointD<D>::Constant(h), origin,
                               [&](const PointD<D>& x) { return (x - c).norm() - r; });
}

template <unsigned D>
std::shared_ptr<ImplicitSurfaceDomain<D>> sphereDomain(const PointD<D>& c, double r, int n,
                                                       double h,
                                                       ImplicitDomainOptions opt = {}) {
  return std::make_shared<ImplicitSurfaceDomain<D>>(sphereGrid<D>(c, r, n, h), opt);
}

template <unsigned D>
PointD<D> randomUnit(std::mt19937_64& rng) {
  PointD<D> v;
  do {
    for (unsigned a = 0; a < D; ++a) v(a) = 2 * uniform(rng) - 1;
  } while (v.norm() < 0.1 || v.norm() > 1);
  return v.normalized();
}

}  // namespace pssm::test
