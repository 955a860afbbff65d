// Consensus splitting: on a rounded corner where the parents' normals differ by 70° between two
// shapes, the child goes to the same side of its parent on both shapes for every seed.
#include <gtest/gtest.h>

#include <cmath>

#include "pssm/Optimize/ConsensusSplit.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

using namespace pssm;

namespace {
// rounded square: half-size 8, corner radius 3 (corner centres at (+-5, +-5))
double roundedSquare(const PointD<2>& p) {
  const PointD<2> q = p.cwiseAbs() - PointD<2>(5, 5);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - 3.0;
}

double orientation(const PointD<2>& centre, const PointD<2>& parent, const PointD<2>& child) {
  const PointD<2> a = parent - centre, b = child - parent;
  return a.x() * b.y() - a.y() * b.x();  // > 0: counter-clockwise around the corner centre
}
}  // namespace

TEST(ConsensusSplit, ChildOnTheSameSideOnEveryShapeAtACorner) {
  const auto grid = ScalarGrid<2>::sample({48, 48}, PointD<2>(0.5, 0.5), PointD<2>(-11.75, -11.75), roundedSquare);
  auto domain = std::make_shared<ImplicitSurfaceDomain<2>>(grid);
  const PointD<2> c(-5, -5);
  const double th0 = 190.0 * M_PI / 180, th1 = 260.0 * M_PI / 180;
  int agreeing = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    ParticleSystem<2> ps(2, 1);
    ps.setDomain(0, domain);
    ps.setDomain(1, domain);
    PositionsD<2> p0(1, 2), p1(1, 2);
    p0.row(0) = (c + 3 * PointD<2>(std::cos(th0), std::sin(th0))).transpose();
    p1.row(0) = (c + 3 * PointD<2>(std::cos(th1), std::sin(th1))).transpose();
    ps.setAllLocalPositions({p0, p1});
    const SplitReport r = consensusSplit<2>(ps, 0, 1, seed);
    EXPECT_EQ(r.added, 1);
    ASSERT_EQ(ps.numParticles(0), 2);
    const double o0 = orientation(c, ps.localPosition(0, 0), ps.localPosition(0, 1));
    const double o1 = orientation(c, ps.localPosition(1, 0), ps.localPosition(1, 1));
    EXPECT_GT(o0 * o1, 0.0) << "seed " << seed;
    agreeing += o0 * o1 > 0;
    // children lie on the surface, one spacing (0.5) from the parent
    EXPECT_LT(std::abs(roundedSquare(ps.localPosition(0, 1))), 1e-3);
    EXPECT_NEAR((ps.localPosition(0, 1) - ps.localPosition(0, 0)).norm(), 0.5, 0.05);
  }
  EXPECT_EQ(agreeing, 40);
}
