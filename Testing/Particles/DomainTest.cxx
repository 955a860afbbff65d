#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>

#include "TestShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

using namespace pssm;
using namespace pssm::test;

namespace {

template <unsigned D>
void checkDerivativesByFiniteDifferences(const ImplicitSurfaceDomain<D>& dom,
                                         const PointD<D>& c, double r, std::mt19937_64& rng) {
  const double h = 1e-4;
  for (int trial = 0; trial < 50; ++trial) {
    const PointD<D> x = c + (r + 3 * (uniform(rng) - 0.5)) * randomUnit<D>(rng);
    const PointD<D> g = dom.gradient(x);
    const MatrixD<D> H = dom.hessian(x);
    for (unsigned a = 0; a < D; ++a) {
      const PointD<D> e = PointD<D>::Unit(a) * h;
      const double fd = (dom.value(x + e) - dom.value(x - e)) / (2 * h);
      EXPECT_NEAR(g(a), fd, 1e-6) << "gradient axis " << a;
      const PointD<D> fdH = (dom.gradient(x + e) - dom.gradient(x - e)) / (2 * h);
      for (unsigned b = 0; b < D; ++b) EXPECT_NEAR(H(b, a), fdH(b), 1e-5) << "hessian " << a << b;
    }
    EXPECT_LT((H - H.transpose()).norm(), 1e-12);
  }
}

}  // namespace

TEST(ImplicitSurfaceDomain, DerivativesMatchFiniteDifferences3D) {
  std::mt19937_64 rng(1);
  const PointD<3> c(1.5, -2.0, 0.25);
  checkDerivativesByFiniteDifferences(*sphereDomain<3>(c, 12, 36, 1.0), c, 12, rng);
}

TEST(ImplicitSurfaceDomain, DerivativesMatchFiniteDifferences2D) {
  std::mt19937_64 rng(2);
  const PointD<2> c(3, 4);
  checkDerivativesByFiniteDifferences(*sphereDomain<2>(c, 10, 32, 0.8), c, 10, rng);
}

TEST(ImplicitSurfaceDomain, InterpolatesTheAnalyticDistanceAndItsGradient) {
  std::mt19937_64 rng(3);
  const PointD<3> c(0, 0, 0);
  const double r = 15;
  const auto dom = sphereDomain<3>(c, r, 44, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const PointD<3> x = (r + 6 * (uniform(rng) - 0.5)) * randomUnit<3>(rng);
    EXPECT_NEAR(dom->value(x), x.norm() - r, 2e-3);
    EXPECT_LT((dom->normal(x) - x.normalized()).norm(), 2e-3);
  }
}

TEST(ImplicitSurfaceDomain, InterpolatesEveryVoxelExactly) {
  // An interpolating spline: value() at a voxel centre is the voxel's value, borders included.
  std::mt19937_64 rng(9);
  ScalarGrid<2> g = ScalarGrid<2>::sample({9, 7}, PointD<2>(0.5, 2), PointD<2>(-1, 3),
                                          [&](const PointD<2>& x) { return x(0) - 1 + uniform(rng); });
  const ImplicitSurfaceDomain<2> dom(g);
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 9; ++i)
      EXPECT_NEAR(dom.value(g.physicalPoint({i, j})), g.values[g.linearIndex({i, j})], 1e-5);
  // 3D with long (truncated recursive start) and short (exact start) lines.
  ScalarGrid<3> h = ScalarGrid<3>::sample({30, 5, 21}, PointD<3>(1, 0.7, 1.3), PointD<3>::Zero(),
                                          [&](const PointD<3>& x) { return x(2) - 9 + 3 * uniform(rng); });
  const ImplicitSurfaceDomain<3> dom3(h);
  for (int k = 0; k < 21; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 30; ++i)
        ASSERT_NEAR(dom3.value(h.physicalPoint({i, j, k})), h.values[h.linearIndex({i, j, k})], 1e-5);
}

TEST(ImplicitSurfaceDomain, ProjectionLandsOnTheAnalyticSphere) {
  std::mt19937_64 rng(4);
  for (double h : {1.0, 0.7}) {
    const PointD<3> c(2, 1, -1);
    const double r = 12;
    const auto dom = sphereDomain<3>(c, r, int(36 / h), h);
    for (int trial = 0; trial < 300; ++trial) {
      const PointD<3> x = c + (r + 3.5 * h * (2 * uniform(rng) - 1)) * randomUnit<3>(rng);
      PointD<3> p;
      ASSERT_TRUE(dom->tryProject(x, p));
      EXPECT_LT(std::abs(dom->value(p)), 1e-5 * h);          // on the interpolated zero set
      EXPECT_LT(std::abs((p - c).norm() - r), 1e-3 * h);     // and on the analytic sphere
      EXPECT_TRUE(dom->isValid(p));
    }
  }
}

TEST(ImplicitSurfaceDomain, ProjectionKeepsPointsAlreadyOnTheSurface) {
  const auto dom = sphereDomain<3>(PointD<3>::Zero(), 10, 30, 1.0);
  const PointD<3> p = dom->project(PointD<3>(10.4, 0.3, -0.2));
  PointD<3> q;
  ASSERT_TRUE(dom->tryProject(p, q));
  EXPECT_EQ(p, q);  // bit-for-bit: resuming from written particles does not move them
}

TEST(ImplicitSurfaceDomain, SphereCurvatureIsOneOverRadius) {
  std::mt19937_64 rng(5);
  for (double r : {8.0, 14.0}) {
    const auto dom = sphereDomain<3>(PointD<3>::Zero(), r, int(2 * r + 12), 1.0);
    for (int trial = 0; trial < 50; ++trial) {
      const PointD<3> p = dom->project(r * randomUnit<3>(rng));
      const auto k = dom->principalCurvatures(p);
      EXPECT_NEAR(k(0), 1 / r, 0.01 / r);
      EXPECT_NEAR(k(1), 1 / r, 0.01 / r);
      EXPECT_NEAR(dom->curvatureMagnitude(p), std::sqrt(2.0) / r, 0.01 / r);
      // dn/dx of the sphere's normal field is (I - n n^T)/r.
      const PointD<3> n = p.normalized();
      const MatrixD<3> J = (MatrixD<3>::Identity() - n * n.transpose()) / r;
      EXPECT_LT((dom->normalJacobian(p) - J).norm(), 0.01 / r);
    }
  }
  const auto circle = sphereDomain<2>(PointD<2>::Zero(), 9, 30, 1.0);
  const auto k = circle->principalCurvatures(circle->project(PointD<2>(6, 7)));
  EXPECT_NEAR(k(0), 1 / 9.0, 0.01 / 9);
}

TEST(ImplicitSurfaceDomain, CurvatureSmoothingRemovesVoxelNoise) {
  // A sphere DT with a 0.3-voxel ripple of wavelength ~2.5 voxels (like a DT of a binary image):
  // its own Hessian is noise; the default smoothing (sigma = 2 voxels) recovers 1/r.
  const double r = 14;
  const auto noisy = [&](const PointD<3>& x) {
    return x.norm() - r + 0.3 * std::sin(2.5 * x(0)) * std::sin(2.5 * x(1)) * std::sin(2.5 * x(2));
  };
  const ScalarGrid<3> g = ScalarGrid<3>::sample({44, 44, 44}, PointD<3>::Ones(),
                                                PointD<3>::Constant(-21.5), noisy);
  ImplicitDomainOptions raw;
  raw.curvatureSmoothing = 0;
  const ImplicitSurfaceDomain<3> smooth(g), rough(g, raw);
  std::mt19937_64 rng(7);
  double errSmooth = 0, errRough = 0;
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    const PointD<3> p = smooth.project(r * randomUnit<3>(rng));
    const double k = 1 / p.norm();
    errSmooth += (smooth.principalCurvatures(p) - PointD<2>(k, k)).norm() / k / n;
    errRough += (rough.principalCurvatures(p) - PointD<2>(k, k)).norm() / k / n;
  }
  EXPECT_LT(errSmooth, 0.05);
  EXPECT_GT(errRough, 1.0);
}

TEST(ImplicitSurfaceDomain, AnisotropicSpacingAndRotatedDirection) {
  // The same sphere sampled on a rotated, anisotropic grid: physical answers must not change.
  const PointD<3> c(5, -3, 2);
  const double r = 10;
  ScalarGrid<3> g;
  g.size = {34, 30, 26};
  g.spacing = PointD<3>(0.8, 0.9, 1.1);
  g.direction = Eigen::AngleAxisd(0.4, PointD<3>(1, 2, 3).normalized()).toRotationMatrix();
  g.origin = PointD<3>::Zero();
  const PointD<3> mid = g.physicalPoint({17, 15, 13});
  g.origin = c - (mid - g.origin);
  g.values.resize(g.voxelCount());
  std::array<int, 3> k{};
  for (std::size_t i = 0; i < g.values.size(); ++i) {
    g.values[i] = float((g.physicalPoint(k) - c).norm() - r);
    for (int a = 0; a < 3; ++a) {
      if (++k[a] < g.size[a]) break;
      k[a] = 0;
    }
  }
  const ImplicitSurfaceDomain<3> dom(g);
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 100; ++trial) {
    const PointD<3> u = randomUnit<3>(rng);
    const PointD<3> p = dom.project(c + (r + 1.5 * (2 * uniform(rng) - 1)) * u);
    EXPECT_LT(std::abs((p - c).norm() - r), 2e-3);
    EXPECT_LT((dom.normal(p) - (p - c).normalized()).norm(), 2e-3);
  }
}

TEST(ImplicitSurfaceDomain, StepsLeavingImageOrBandAreShortenedOrRejected) {
  ImplicitDomainOptions opt;
  opt.narrowBand = 3;
  const auto dom = sphereDomain<3>(PointD<3>::Zero(), 10, 26, 1.0, opt);  // image [-12.5, 12.5]
  const PointD<3> p = dom->project(PointD<3>(10, 0, 0));
  EXPECT_TRUE(dom->isInside(p));
  EXPECT_FALSE(dom->isInside(PointD<3>(13, 0, 0)));  // outside the image
  EXPECT_FALSE(dom->isInside(PointD<3>(4, 0, 0)));   // |phi| = 6 > band 3
  // A step out of the image along +x is cut to stay inside (image bound x = 12.5, band 13).
  const double t = dom->clampStep(p, PointD<3>(10, 0, 0));
  EXPECT_GT(t, 0);
  EXPECT_LT(t, 0.3);
  EXPECT_TRUE(dom->isInside(p + t * PointD<3>(10, 0, 0)));
  // Huge, NaN and infinite steps never crash and never move the particle off the surface.
  for (const PointD<3>& s : {PointD<3>(1e9, 0, 0), PointD<3>(std::nan(""), 0, 0),
                             PointD<3>(0, std::numeric_limits<double>::infinity(), 0)}) {
    const StepResult<3> m = dom->move(p, s);
    EXPECT_TRUE(dom->isValid(m.position));
    EXPECT_LT(std::abs(dom->value(m.position)), 1e-4);
    EXPECT_NE(m.status, StepStatus::Accepted);
  }
  const StepResult<3> nan = dom->move(p, PointD<3>(std::nan(""), 0, 0));
  EXPECT_EQ(nan.status, StepStatus::Rejected);
  EXPECT_EQ(nan.position, p);
  // An ordinary tangent step is accepted and stays on the surface.
  const StepResult<3> ok = dom->move(p, PointD<3>(0, 0.5, 0));
  EXPECT_EQ(ok.status, StepStatus::Accepted);
  EXPECT_NEAR(ok.position.norm(), 10, 1e-3);
}

TEST(ImplicitSurfaceDomain, FirstParticleIsDeterministicValidAndRespectsConstraints) {
  const auto a = sphereDomain<3>(PointD<3>::Zero(), 10, 30, 1.0);
  const auto b = sphereDomain<3>(PointD<3>::Zero(), 10, 30, 1.0);
  const PointD<3> p = a->firstParticle();
  EXPECT_EQ(p, b->firstParticle());
  EXPECT_NEAR(p.norm(), 10, 1e-3);
  EXPECT_GT(p.dot(PointD<3>::Ones().normalized()), 9.0);  // farthest along (1,1,1)
  // Keep only x < -2: the first particle moves to the kept side.
  ConstraintSet<3> cs;
  cs.planes.push_back(PlaneConstraint<3>::fromPointNormal(PointD<3>(-2, 0, 0), PointD<3>(-1, 0, 0)));
  a->setConstraints(cs);
  const PointD<3> q = a->firstParticle();
  EXPECT_LT(q(0), -2);
  EXPECT_TRUE(a->isValid(q));
}

TEST(ImplicitSurfaceDomain, ReadsADistanceTransformFile) {
  const auto path = (std::filesystem::temp_directory_path() / "pssm_particles_sphere_dt.nrrd").string();
  const ScalarGrid<3> g = sphereGrid<3>(PointD<3>(1, 2, 3), 8, 24, 1.0);
  auto img = FloatImage3::New();
  FloatImage3::SizeType size;
  for (int a = 0; a < 3; ++a) size[a] = 24;
  img->SetRegions(FloatImage3::RegionType(size));
  FloatImage3::PointType origin;
  for (int a = 0; a < 3; ++a) origin[a] = g.origin(a);
  img->SetOrigin(origin);
  img->Allocate();
  std::copy(g.values.begin(), g.values.end(), img->GetBufferPointer());
  writeImage<3>(path, img.GetPointer());
  const ImplicitSurfaceDomain<3> fromFile(path);
  const ImplicitSurfaceDomain<3> inMemory(g);
  const PointD<3> x(8.5, 3, 4);
  EXPECT_NEAR(fromFile.value(x), inMemory.value(x), 1e-9);
  EXPECT_EQ(fromFile.firstParticle(), inMemory.firstParticle());
  std::remove(path.c_str());
  EXPECT_THROW(ImplicitSurfaceDomain<3>{std::string("/nonexistent/dt.nrrd")}, IOError);
}

TEST(ImplicitSurfaceDomain, RejectsGridsWithoutSurface) {
  const ScalarGrid<2> g = ScalarGrid<2>::sample({8, 8}, PointD<2>::Ones(), PointD<2>::Zero(),
                                                [](const PointD<2>&) { return 1.0; });
  try {
    ImplicitSurfaceDomain<2> d(g, {}, "flat.nrrd");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "flat.nrrd: the distance transform has no zero level set (no sign change)");
  }
  ScalarGrid<2> small = g;
  small.size = {3, 8};
  small.values.resize(24);
  EXPECT_THROW(ImplicitSurfaceDomain<2>{small}, InvalidArgument);
}
