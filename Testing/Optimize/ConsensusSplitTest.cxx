// Consensus splitting: on a rounded corner where the parents' normals differ by 70° between two
// shapes, the child goes to the same side of its parent on both shapes for every seed.
#include <gtest/gtest.h>

#include <cmath>

#include "pssm/Common/Exceptions.h"
#include "pssm/Optimize/ConsensusSplit.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

using namespace pssm;

namespace {
// rounded square: half-size 8, corner radius 3 (corner centres at (+-5, +-5))
double roundedSquare(const PointD<2>& p) {
  const PointD<2> q = p.cwiseAbs() - PointD<2>(5, 5);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - 3.0;
}

// Spheres of the given radii at different centres, one domain per shape.
ParticleSystem<3> sphereSystem(const std::vector<double>& radii) {
  ParticleSystem<3> ps(int(radii.size()), 1);
  for (int dom = 0; dom < ps.numDomains(); ++dom) {
    const double r = radii[std::size_t(dom)];
    const PointD<3> c(3.0 * dom, -1.0 * dom, 0.5);
    const int n = int(2 * r + 10);
    const auto g = ScalarGrid<3>::sample({n, n, n}, PointD<3>::Ones(), c - PointD<3>::Constant(0.5 * (n - 1)),
                                         [&](const PointD<3>& x) { return (x - c).norm() - r; });
    ps.setDomain(dom, std::make_shared<ImplicitSurfaceDomain<3>>(g));
  }
  return ps;
}

void splitTo(ParticleSystem<3>& ps, int target, std::uint64_t seed = 1) {
  while (ps.numParticles(0) < target)
    consensusSplit<3>(ps, 0, std::min(ps.numParticles(0), target - ps.numParticles(0)), seed);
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

TEST(ConsensusSplit, ReachesAnyCountAndStaysOnTheSurface) {
  ParticleSystem<3> ps = sphereSystem({8, 10, 12});
  ps.initializeSingleParticle();
  splitTo(ps, 100);
  EXPECT_EQ(ps.numParticles(0), 100);
  for (int dom = 0; dom < 3; ++dom) {
    const auto& d = dynamic_cast<const ImplicitSurfaceDomain<3>&>(ps.domain(dom));
    ASSERT_EQ(ps.localPositions(dom).rows(), 100);
    for (int i = 0; i < 100; ++i) EXPECT_LT(std::abs(d.value(ps.localPosition(dom, i))), 1e-4);
  }
  ParticleSystem<3> odd = sphereSystem({9});
  odd.initializeSingleParticle();
  for (int target : {1, 2, 3, 7, 37}) {
    splitTo(odd, target);
    EXPECT_EQ(odd.numParticles(0), target);
  }
}

TEST(ConsensusSplit, ChildHasTheSameOffsetOnIdenticalShapes) {
  // identical spheres at different centres: every child sits at the same offset from its parent
  ParticleSystem<3> ps = sphereSystem({10, 10, 10});
  ps.initializeSingleParticle();
  splitTo(ps, 16);
  for (int i = 0; i < 16; ++i) {
    const PointD<3> ref = ps.localPosition(0, i) - ps.domain(0).firstParticle();
    for (int dom = 1; dom < 3; ++dom) {
      const PointD<3> rel = ps.localPosition(dom, i) - ps.domain(dom).firstParticle();
      EXPECT_LT((rel - ref).norm(), 1e-3) << "particle " << i << " domain " << dom;
    }
  }
}

TEST(ConsensusSplit, KeepsParentIndicesAndIsDeterministic) {
  ParticleSystem<3> a = sphereSystem({8, 11});
  ParticleSystem<3> b = sphereSystem({8, 11});
  a.initializeSingleParticle();
  b.initializeSingleParticle();
  splitTo(a, 8);
  splitTo(b, 8);
  const PositionsD<3> before = a.localPositions(0);
  consensusSplit<3>(a, 0, 5, 1);
  consensusSplit<3>(b, 0, 5, 1);
  EXPECT_EQ(a.localPositions(0).topRows(8), before);  // parents unchanged, children appended
  for (int dom = 0; dom < 2; ++dom) EXPECT_EQ(a.localPositions(dom), b.localPositions(dom));
  EXPECT_THROW(consensusSplit<3>(a, 0, 14, 1), InvalidArgument);
}

TEST(ConsensusSplit, RespectsConstraints) {
  ParticleSystem<3> ps = sphereSystem({10, 12});
  for (int dom = 0; dom < 2; ++dom) {
    auto d = std::const_pointer_cast<SurfaceDomain<3>>(ps.domainPointer(dom));
    ConstraintSet<3> cs;
    const PointD<3> c(3.0 * dom, -1.0 * dom, 0.5);
    cs.planes.push_back(PlaneConstraint<3>::fromPointNormal(c, PointD<3>(0, 0, 1)));
    d->setConstraints(cs);
  }
  ps.initializeSingleParticle();
  splitTo(ps, 64);
  for (int dom = 0; dom < 2; ++dom)
    for (int i = 0; i < 64; ++i) EXPECT_TRUE(ps.domain(dom).isValid(ps.localPosition(dom, i)));
}
