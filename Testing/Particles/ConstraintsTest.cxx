#include <gtest/gtest.h>

#include "TestShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Particles/Constraints.h"

using namespace pssm;
using namespace pssm::test;

TEST(Constraints, PlaneFromThreePointsFollowsTheReferenceOrientation) {
  // First plane of the reference cutting_plane.xml: "10 10 0 -10 -10 0 10 -10 0".
  const auto p = planeFromThreePoints({10, 10, 0}, {-10, -10, 0}, {10, -10, 0});
  EXPECT_LT((p.normal - PointD<3>(0, 0, 1)).norm(), 1e-15);  // (p1-p0) x (p2-p0) = +z
  EXPECT_GT(p.signedDistance({0, 0, 5}), 0);                  // kept
  EXPECT_LT(p.signedDistance({0, 0, -5}), 0);                 // removed
  EXPECT_NEAR(p.signedDistance({3, 4, 2.5}), 2.5, 1e-14);
  EXPECT_LT((p.closestPoint({3, 4, 2.5}) - PointD<3>(3, 4, 0)).norm(), 1e-14);
  // Second and third planes: normals -y and +x (the kept region is one octant).
  EXPECT_LT((planeFromThreePoints({10, 0, 10}, {-10, 0, 10}, {10, 0, -10}).normal -
             PointD<3>(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((planeFromThreePoints({0, 10, 10}, {0, -10, 10}, {0, 10, -10}).normal -
             PointD<3>(1, 0, 0)).norm(), 1e-15);
  try {
    planeFromThreePoints({0, 0, 0}, {1, 1, 1}, {2, 2, 2});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "cutting plane: the three points are collinear");
  }
}

TEST(Constraints, SphereSignGivesTheKeptSide) {
  const auto outside = SphereConstraint<3>::fromSignedRadius({0, 10, 0}, 5.0);
  EXPECT_FALSE(outside.keepInside);
  EXPECT_NEAR(outside.signedDistance({0, 10, 8}), 3, 1e-14);
  EXPECT_LT(outside.signedDistance({0, 10, 1}), 0);
  const auto inside = SphereConstraint<3>::fromSignedRadius({0, 0, 0}, -4.0);
  EXPECT_TRUE(inside.keepInside);
  EXPECT_NEAR(inside.signedDistance({1, 0, 0}), 3, 1e-14);
  EXPECT_LT(inside.signedDistance({5, 0, 0}), 0);
  EXPECT_LT((inside.closestPoint({0, 2, 0}) - PointD<3>(0, 4, 0)).norm(), 1e-14);
  EXPECT_THROW(SphereConstraint<3>::fromSignedRadius({0, 0, 0}, 0.0), InvalidArgument);
}

TEST(Constraints, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(1);
  ConstraintSet<3> cs;
  cs.planes.push_back(PlaneConstraint<3>::fromPointNormal({1, 2, 3}, {1, -2, 0.5}));
  cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius({0, 0, 1}, 3.0));
  cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius({1, 0, 0}, -6.0));
  for (int trial = 0; trial < 50; ++trial) {
    const PointD<3> x = 8 * randomUnit<3>(rng) * uniform(rng);
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const PointD<3> g = k < 1 ? cs.planes[0].gradient(x) : cs.spheres[k - 1].gradient(x);
      for (int a = 0; a < 3; ++a) {
        const PointD<3> e = 1e-6 * PointD<3>::Unit(a);
        EXPECT_NEAR(g(a), (cs.signedDistance(k, x + e) - cs.signedDistance(k, x - e)) / 2e-6, 1e-6);
      }
      // The closest point lies on the primitive and x - closest is along the gradient.
      const PointD<3> q = cs.closestPoint(k, x);
      EXPECT_NEAR(cs.signedDistance(k, q), 0, 1e-12);
      EXPECT_LT(((x - q) - cs.signedDistance(k, x) * g).norm(), 1e-9);
    }
  }
}

TEST(Constraints, StepLimiterNeverCrosses) {
  std::mt19937_64 rng(2);
  ConstraintSet<3> cs;
  cs.planes.push_back(planeFromThreePoints({10, 10, 0}, {-10, -10, 0}, {10, -10, 0}));
  cs.planes.push_back(PlaneConstraint<3>::fromPointNormal({0, 0, 0}, {1, 1, 0}));
  cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius({2, -2, 3}, 2.0));
  cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius({0, 0, 0}, -12.0));
  int valid = 0, cut = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const PointD<3> x = 12 * uniform(rng) * randomUnit<3>(rng);
    const PointD<3> step = 15 * uniform(rng) * randomUnit<3>(rng);
    for (double margin : {0.0, 0.3}) {
      if (cs.minSignedDistance(x) < margin) continue;
      ++valid;
      const double t = cs.limitStep(x, step, margin);
      ASSERT_GE(t, 0);
      ASSERT_LE(t, 1);
      if (t < 1) ++cut;
      // Every point of the shortened segment keeps the margin.
      for (int s = 0; s <= 20; ++s)
        ASSERT_GE(cs.minSignedDistance(x + (t * s / 20.0) * step), margin - 1e-12)
            << "trial " << trial;
    }
  }
  EXPECT_GT(valid, 1000);
  EXPECT_GT(cut, 100);  // the test exercises real cuts
}

TEST(Constraints, ViolatedPrimitiveAllowsMovingBack) {
  ConstraintSet<3> cs;
  cs.planes.push_back(PlaneConstraint<3>::fromPointNormal({0, 0, 0}, {0, 0, 1}));
  const PointD<3> x(0, 0, -1);  // violating
  EXPECT_TRUE(cs.isViolated(x));
  EXPECT_EQ(cs.limitStep(x, PointD<3>(0, 0, 2)), 1.0);   // back to the kept side
  EXPECT_EQ(cs.limitStep(x, PointD<3>(0, 0, -1)), 0.0);  // never deeper
}

TEST(Constraints, VirtualParticlesAreClosestBoundaryPoints) {
  ConstraintSet<3> cs;
  cs.planes.push_back(PlaneConstraint<3>::fromPointNormal({0, 0, 0}, {0, 0, 1}));
  cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius({5, 0, 0}, 1.0));
  std::vector<PointD<3>> v;
  cs.virtualParticles({5, 0, 2}, 10.0, v);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_LT((v[0] - PointD<3>(5, 0, 0)).norm(), 1e-14);
  EXPECT_LT((v[1] - PointD<3>(5, 0, 1)).norm(), 1e-14);
  cs.virtualParticles({5, 0, 2}, 1.5, v);  // the plane is 2 away: only the sphere
  ASSERT_EQ(v.size(), 1u);
  EXPECT_LT((v[0] - PointD<3>(5, 0, 1)).norm(), 1e-14);
}

TEST(Constraints, RandomWalkOnConstrainedSphereNeverViolates) {
  // The reference's octant setup (three cutting planes through the centre) plus a sphere hole.
  const auto dom = sphereDomain<3>(PointD<3>::Zero(), 10, 28, 1.0);
  ConstraintSet<3> cs;
  cs.planes.push_back(planeFromThreePoints({10, 10, 0}, {-10, -10, 0}, {10, -10, 0}));
  cs.planes.push_back(planeFromThreePoints({10, 0, 10}, {-10, 0, 10}, {10, 0, -10}));
  cs.planes.push_back(planeFromThreePoints({0, 10, 10}, {0, -10, 10}, {0, 10, -10}));
  cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius({5.77, -5.77, 5.77}, 3.0));
  dom->setConstraints(cs);
  std::mt19937_64 rng(3);
  PointD<3> x = dom->firstParticle();
  ASSERT_TRUE(dom->isValid(x));
  int moved = 0;
  for (int it = 0; it < 5000; ++it) {
    const PointD<3> step = dom->projectToTangent(x, 3 * uniform(rng) * randomUnit<3>(rng));
    const StepResult<3> r = dom->move(x, step);
    ASSERT_TRUE(dom->isValid(r.position)) << "iteration " << it;
    ASSERT_GE(cs.minSignedDistance(r.position), 0);
    ASSERT_LT(std::abs(r.position.norm() - 10), 2e-3);
    if (r.status != StepStatus::Rejected) ++moved;
    x = r.position;
  }
  EXPECT_GT(moved, 2500);
}

TEST(Constraints, TwoDimensionalLineAndCircle) {
  // 2D: a line keeps y >= 2 of a circle of radius 10, a circle of radius 2 cuts a hole at the top.
  const auto dom = sphereDomain<2>(PointD<2>::Zero(), 10, 32, 1.0);
  ConstraintSet<2> cs;
  cs.planes.push_back(PlaneConstraint<2>::fromPointNormal({0, 2}, {0, 1}));
  cs.spheres.push_back(SphereConstraint<2>::fromSignedRadius({0, 10}, 2.0));
  dom->setConstraints(cs);
  std::mt19937_64 rng(4);
  PointD<2> x = dom->firstParticle();
  ASSERT_TRUE(dom->isValid(x));
  for (int it = 0; it < 3000; ++it) {
    const PointD<2> step = dom->projectToTangent(x, 4 * (uniform(rng) - 0.5) * randomUnit<2>(rng));
    x = dom->move(x, step).position;
    ASSERT_GE(x(1), 2.0);
    ASSERT_GE((x - PointD<2>(0, 10)).norm(), 2.0);
    ASSERT_LT(std::abs(x.norm() - 10), 2e-3);
  }
}
