#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>

#include "TestShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Particles/ParticleSystem.h"

using namespace pssm;
using namespace pssm::test;

namespace {

/// Shapes = spheres of the given radii at different centres, one domain per shape.
ParticleSystem<3> sphereSystem(const std::vector<double>& radii, int domainsPerShape = 1) {
  ParticleSystem<3> ps(int(radii.size()) / domainsPerShape, domainsPerShape);
  for (int dom = 0; dom < ps.numDomains(); ++dom) {
    const double r = radii[std::size_t(dom)];
    const PointD<3> c(3.0 * dom, -1.0 * dom, 0.5);
    ps.setDomain(dom, sphereDomain<3>(c, r, int(2 * r + 10), 1.0));
  }
  return ps;
}

/// `target` particles on every domain of type d: each domain's even subsample of its surface
/// samples (the splits themselves are Optimize's); other types keep theirs.
template <unsigned D>
void splitTo(ParticleSystem<D>& ps, int d, int target) {
  std::vector<PositionsD<D>> all;
  for (int dom = 0; dom < ps.numDomains(); ++dom) {
    if (ps.typeOf(dom) != d) {
      all.push_back(ps.localPositions(dom));
      continue;
    }
    const auto samples = ps.domain(dom).surfaceSamples(std::size_t(target));
    if (int(samples.size()) != target) throw InvalidArgument("too few surface samples");
    PositionsD<D> P(target, int(D));
    for (int i = 0; i < target; ++i) P.row(i) = samples[std::size_t(i)].transpose();
    all.push_back(P);
  }
  ps.setAllLocalPositions(all);
}

}  // namespace

// Split rounds themselves (consensus and coverage splits) are tested in
// Testing/Optimize/ConsensusSplitTest.cxx; the particle system only supplies the directions.
TEST(ParticleSystem, SplitDirectionDependsOnlyOnSeedTypeAndIndex) {
  EXPECT_EQ(ParticleSystem<3>::splitDirection(1, 0, 5), ParticleSystem<3>::splitDirection(1, 0, 5));
  EXPECT_NE(ParticleSystem<3>::splitDirection(1, 0, 5), ParticleSystem<3>::splitDirection(2, 0, 5));
  EXPECT_NE(ParticleSystem<3>::splitDirection(1, 0, 5), ParticleSystem<3>::splitDirection(1, 1, 5));
  EXPECT_NE(ParticleSystem<3>::splitDirection(1, 0, 5), ParticleSystem<3>::splitDirection(1, 0, 6));
  EXPECT_NEAR(ParticleSystem<3>::splitDirection(7, 1, 9).norm(), 1.0, 1e-15);
  EXPECT_NEAR(ParticleSystem<2>::splitDirection(7, 1, 9).norm(), 1.0, 1e-15);
}

TEST(ParticleSystem, WorldIsProcrustesTimesPrefixTimesLocal) {
  ParticleSystem<3> ps = sphereSystem({8, 9});
  ps.initializeSingleParticle();
  splitTo(ps, 0, 4);
  Eigen::Matrix4d prefix = Eigen::Matrix4d::Identity();
  prefix.topLeftCorner<3, 3>() = 2.0 * Eigen::AngleAxisd(0.3, PointD<3>::UnitZ()).toRotationMatrix();
  prefix.topRightCorner<3, 1>() = PointD<3>(1, 2, 3);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topRightCorner<3, 1>() = PointD<3>(-4, 0, 1);
  ps.setPrefixTransform(1, prefix);
  ps.setProcrustesTransform(1, T);
  for (int i = 0; i < 4; ++i) {
    const PointD<3> x = ps.localPosition(1, i);
    const Eigen::Vector4d h = T * prefix * Eigen::Vector4d(x(0), x(1), x(2), 1);
    EXPECT_LT((ps.worldPosition(1, i) - h.head<3>()).norm(), 1e-12);
    EXPECT_LT((ps.worldPositions(1).row(i).transpose() - h.head<3>()).norm(), 1e-12);
  }
  // Chain rule: d/dlocal of f(world) = A^T grad f; check with f = w . world.
  const PointD<3> w(0.3, -1, 2);
  const PointD<3> x = ps.localPosition(1, 0);
  const PointD<3> g = ps.worldGradientToLocal(1, w);
  for (int a = 0; a < 3; ++a) {
    const PointD<3> e = 1e-6 * PointD<3>::Unit(a);
    const double fd = (w.dot(applyTransform<3>(ps.localToWorld(1), x + e)) -
                       w.dot(applyTransform<3>(ps.localToWorld(1), x - e))) / 2e-6;
    EXPECT_NEAR(g(a), fd, 1e-8);
  }
}

TEST(ParticleSystem, ShapeMatrixLayoutConcatenatesDomains) {
  ParticleSystem<3> ps = sphereSystem({8, 9, 10, 11}, 2);  // 2 shapes x 2 domains
  ps.initializeSingleParticle();
  splitTo(ps, 0, 3);
  splitTo(ps, 1, 5);
  EXPECT_EQ(ps.particlesPerShape(), 8);
  EXPECT_EQ(ps.shapeRowOffset(1), 9);
  const Matrix Y = ps.shapeMatrix();
  ASSERT_EQ(Y.rows(), 24);
  ASSERT_EQ(Y.cols(), 2);
  for (int s = 0; s < 2; ++s)
    for (int d = 0; d < 2; ++d)
      for (int i = 0; i < ps.numParticles(d); ++i)
        for (int k = 0; k < 3; ++k)
          EXPECT_EQ(Y(ps.shapeRowOffset(d) + 3 * i + k, s),
                    ps.worldPosition(ps.domainIndex(s, d), i)(k));
}

TEST(ParticleSystem, ProcrustesRemovesPlantedPose) {
  // Shape 1 = shape 0 rotated, scaled and moved by its prefix: after Procrustes the world
  // shapes coincide.
  ParticleSystem<3> ps(2, 1);
  const auto dom = sphereDomain<3>(PointD<3>::Zero(), 10, 30, 1.0);
  ps.setDomain(0, dom);
  ps.setDomain(1, dom);
  ps.initializeSingleParticle();
  splitTo(ps, 0, 20);
  // Make the shapes non-symmetric: shape 1 gets the same local points as shape 0.
  ps.setAllLocalPositions({ps.localPositions(0), ps.localPositions(0)});
  Eigen::Matrix4d prefix = Eigen::Matrix4d::Identity();
  prefix.topLeftCorner<3, 3>() = 1.7 * Eigen::AngleAxisd(1.1, PointD<3>(1, 1, 0).normalized()).toRotationMatrix();
  prefix.topRightCorner<3, 1>() = PointD<3>(5, -2, 8);
  ps.setPrefixTransform(1, prefix);
  ProcrustesOptions opt;
  ASSERT_TRUE(ps.alignProcrustes(opt));
  EXPECT_LT((ps.worldPositions(0) - ps.worldPositions(1)).norm(), 1e-8);
  opt.minimumPoints = 21;
  EXPECT_FALSE(ps.alignProcrustes(opt));
}

TEST(ParticleSystem, SetPositionsValidatesAndNeighboursFollowMoves) {
  ParticleSystem<3> ps = sphereSystem({10, 10});
  PositionsD<3> P(3, 3);
  P << 10, 0, 0, 0, 10, 0, 0, 0, 10;
  PositionsD<3> Q = P;
  Q.rowwise() += PointD<3>(3, -1, 0.5).transpose();
  PositionsD<3> R = Q.topRows(2);
  try {
    ps.setAllLocalPositions({P, R});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "particle system: domain 1 has 2 particles, other domains of type 0 have 3");
  }
  PositionsD<3> far = P;
  far(0, 0) = 200;
  EXPECT_THROW(ps.setAllLocalPositions({far, Q}), InvalidArgument);
  P.rowwise() += PointD<3>(0, 0, 0.5).transpose();
  ps.setAllLocalPositions({P, Q});
  std::vector<Neighbor> nb;
  ps.neighbors(0, 0, 15.0, nb);
  ASSERT_EQ(nb.size(), 2u);
  EXPECT_EQ(nb[0].index, 1);
  ps.setLocalPosition(0, 2, ps.domain(0).project(PointD<3>(-10, 0, 0.5)));
  ps.neighbors(0, 0, 15.0, nb);
  ASSERT_EQ(nb.size(), 1u);  // particle 2 moved to the far side (distance 20)
  ps.setParticleFixed(0, 1, true);
  EXPECT_TRUE(ps.isParticleFixed(0, 1));
  EXPECT_FALSE(ps.isParticleFixed(0, 0));
  ps.setDomainFixed(1, true);
  EXPECT_TRUE(ps.isParticleFixed(1, 0));
  EXPECT_THROW(ps.setParticleFixed(0, 3, true), InvalidArgument);
}

TEST(ParticleSystem, TwoDimensionalSystem) {
  ParticleSystem<2> ps(2, 1);
  ps.setDomain(0, sphereDomain<2>(PointD<2>(0, 0), 10, 30, 1.0));
  ps.setDomain(1, sphereDomain<2>(PointD<2>(2, 1), 14, 38, 1.0));
  ps.initializeSingleParticle();
  splitTo(ps, 0, 24);
  const auto& d1 = dynamic_cast<const ImplicitSurfaceDomain<2>&>(ps.domain(1));
  for (int i = 0; i < 24; ++i) EXPECT_LT(std::abs(d1.value(ps.localPosition(1, i))), 1e-4);
  ASSERT_TRUE(ps.alignProcrustes({}));
  EXPECT_EQ(ps.shapeMatrix().rows(), 48);
}

// Every index-taking method refuses an index out of range with InvalidArgument (exit 2 in the
// tools), never std::out_of_range or a silent write past the end.
TEST(ParticleSystem, OutOfRangeIndicesAreInvalidArguments) {
  ParticleSystem<3> ps = sphereSystem({10, 10});
  ps.initializeSingleParticle();
  const PointD<3> x(10, 0, 0);
  auto messageOf = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    } catch (const std::exception& e) {
      return std::string("wrong exception type: ") + e.what();
    }
    return std::string("no exception");
  };
  EXPECT_EQ(messageOf([&] { ps.setLocalPosition(0, 1, x); }),
            "particle system: particle 1 out of range in domain 0 (1 particles)");
  EXPECT_EQ(messageOf([&] { ps.setLocalPosition(2, 0, x); }), "particle system: domain 2 out of range (2 domains)");
  EXPECT_EQ(messageOf([&] { ps.setProcrustesTransform(2, TransformD<3>::Identity()); }),
            "particle system: shape 2 out of range (2 shapes)");
  EXPECT_EQ(messageOf([&] { ps.setPrefixTransform(-1, TransformD<3>::Identity()); }),
            "particle system: shape -1 out of range (2 shapes)");
  EXPECT_EQ(messageOf([&] { (void)ps.localToWorld(5); }), "particle system: shape 5 out of range (2 shapes)");
  EXPECT_EQ(messageOf([&] { ps.setParticleFixed(7, 0, true); }),
            "particle system: fixed particle's domain 7 out of range (2 domains)");
  std::vector<Neighbor> nb;
  EXPECT_EQ(messageOf([&] { ps.neighbors(0, 3, 1.0, nb); }),
            "particle system: particle 3 out of range in domain 0 (1 particles)");
}
