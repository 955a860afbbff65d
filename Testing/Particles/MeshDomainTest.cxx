// MeshSurfaceDomain (issue 12, item 1): projection against known geometry and a brute-force
// scan, walks across faces and onto boundaries, normals and their Jacobian by finite
// differences, curvature of spheres and cylinders, the cleaning of degenerate meshes, constraints.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <iostream>
#include <random>

#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Mesh/SurfacePoint.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

using namespace pssm;
using Vec3 = Eigen::Vector3d;

namespace {

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;  // test-only randomness: values need not be portable
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

MeshSurfaceDomain domainOf(const TriangleMesh& m, const std::string& name = "test mesh") {
  return MeshSurfaceDomain(m, MeshDomainOptions{}, name);
}

/// Largest distance of any point of a flat triangle of the mesh from the sphere of radius r
/// (the sagitta of the largest face circumradius): the exact bound of the projection error.
double sphereSagitta(const TriangleMesh& m, double r) {
  double worst = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double la = (b - c).norm(), lb = (a - c).norm(), lc = (a - b).norm();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const double R = la * lb * lc / (4 * area);
    worst = std::max(worst, r - std::sqrt(r * r - R * R));
  }
  return worst;
}

}  // namespace

TEST(MeshSurfaceDomain, ProjectionIsTheExactClosestPointOfTheMesh) {
  const TriangleMesh m = pssm::testing::jitteredSphere(12, 0.2, 7, 2.0);
  const MeshSurfaceDomain dom = domainOf(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> radius(0.3, 4.0);
  double worst = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 x = radius(rng) * randomUnit(rng);
    double exact = 0;
    const SurfacePoint sp = closestSurfacePoint(dom.mesh(), x, &exact);  // O(F) scan
    const auto l = dom.locate(x);
    worst = std::max(worst, std::abs(l.distance - exact));
    EXPECT_NEAR(l.distance, exact, 1e-12);
    EXPECT_NEAR((l.position - x).norm(), exact, 1e-12);
    EXPECT_NEAR((l.position - surfacePosition(dom.mesh(), sp)).norm(), 0.0, 1e-9) << i;
    Vec3 y;
    ASSERT_TRUE(dom.tryProject(x, y));
    EXPECT_EQ(y, l.position);
  }
  std::cout << "[measure] tree vs scan: worst distance difference " << worst << "\n";
  Vec3 y;
  EXPECT_FALSE(dom.tryProject(Vec3(std::nan(""), 0, 0), y));
}

TEST(MeshSurfaceDomain, ProjectionOfAnIcosphereIsWithinItsSagittaOfTheSphere) {
  const double r = 2.0;
  const TriangleMesh m = pssm::testing::icosphere(16, r);
  const MeshSurfaceDomain dom = domainOf(m);
  const double bound = sphereSagitta(m, r);
  std::mt19937_64 rng(5);
  double worst = 0, worstAngle = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 u = randomUnit(rng);
    const Vec3 p = dom.project(Vec3(3.0 * u));
    worst = std::max(worst, r - p.norm());
    EXPECT_GE(p.norm(), r - bound - 1e-12);
    EXPECT_LE(p.norm(), r + 1e-12);
    worstAngle = std::max(worstAngle, std::acos(std::min(1.0, dom.normal(p).dot(p.normalized()))));
  }
  std::cout << "[measure] icosphere(16, r = 2): worst projection error to the sphere " << worst
            << " (sagitta bound " << bound << ", mean edge " << dom.spacing() << "); worst normal angle "
            << worstAngle * 180 / M_PI << " deg\n";
  EXPECT_LT(worstAngle, 1.0 * M_PI / 180);
}

TEST(MeshSurfaceDomain, WalkOnAPlaneIsTheStraightStepAcrossManyFaces) {
  const TriangleMesh m = pssm::testing::planeGrid(20, 10.0, 0.25, 11);  // cells of 0.5
  const MeshSurfaceDomain dom = domainOf(m);
  EXPECT_GT(dom.boundaryEdgeCount(), 0);
  const Vec3 x(2.1, 3.3, 0), step(4.0, 2.5, 0.7);  // normal part dropped
  const auto w = dom.walk(x, step);
  EXPECT_FALSE(w.hitBoundary);
  EXPECT_GT(w.crossings, 8);
  EXPECT_NEAR((w.end.position - Vec3(6.1, 5.8, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(w.length, std::hypot(4.0, 2.5), 1e-12);
  const auto r = dom.move(x, step);
  EXPECT_EQ(r.status, StepStatus::Accepted);
  EXPECT_EQ(r.position, w.end.position);
}

TEST(MeshSurfaceDomain, WalkFollowsACylinderAroundAndAlongItsAxis) {
  const double radius = 1.5, height = 6;
  const TriangleMesh m = pssm::testing::cylinder(96, 24, radius, height);
  const MeshSurfaceDomain dom = domainOf(m);
  const Vec3 x = dom.project(Vec3(radius, 0, 0.5 * height));
  const double phi0 = std::atan2(x(1), x(0));
  // Around: an arc of a quarter turn, walked as repeated steps (what the optimizer does).
  const double arc = 0.5 * M_PI * radius;
  Vec3 p = x;
  for (int k = 0; k < 10; ++k) {
    const Vec3 t = dom.normal(p).cross(Vec3::UnitZ()).normalized() * -1.0;  // counter-clockwise
    p = dom.move(p, t * (arc / 10)).position;
  }
  const double phi = std::atan2(p(1), p(0)) - phi0;
  // The polygonal cylinder's perimeter is 96 * chord: an arc s covers s / (inscribed radius).
  std::cout << "[measure] cylinder quarter-turn walk: angle " << phi * 180 / M_PI << " deg, height drift "
            << p(2) - x(2) << "\n";
  EXPECT_NEAR(phi, 0.5 * M_PI, 0.01);
  EXPECT_NEAR(p(2), x(2), 0.02);  // the staggered rings' faces are not vertical
  EXPECT_NEAR(std::hypot(p(0), p(1)), radius, 2e-3);
  // Along: the step's length on the surface.
  const auto w = dom.walk(x, Vec3(0, 0, 2.0));
  EXPECT_NEAR(w.length, 2.0, 1e-3);
  EXPECT_NEAR(w.end.position(2) - x(2), 2.0, 0.02);
  EXPECT_GT(w.crossings, 3);
}

TEST(MeshSurfaceDomain, AWalkStopsJustInsideABoundaryAndBoundariesRepel) {
  const TriangleMesh m = pssm::testing::planeGrid(10, 5.0, 0.2, 2);
  const MeshSurfaceDomain dom = domainOf(m);
  const Vec3 x(2.5, 2.5, 0);
  const auto w = dom.walk(x, Vec3(10.0, 1.0, 0));  // far past x = 5
  EXPECT_TRUE(w.hitBoundary);
  EXPECT_LT(w.end.position(0), 5.0);
  EXPECT_GT(w.end.position(0), 5.0 - 0.01);
  EXPECT_NEAR(w.end.position(2), 0.0, 1e-12);
  EXPECT_LT(w.length, w.requested);
  const auto r = dom.move(x, Vec3(10.0, 1.0, 0));
  EXPECT_EQ(r.status, StepStatus::Shortened);
  EXPECT_LT(r.fraction, 1.0);
  // From the boundary, outward steps stay on the mesh; inward ones move.
  const auto again = dom.move(r.position, Vec3(1.0, 0, 0));
  EXPECT_LT(again.position(0), 5.0);
  EXPECT_GT(dom.distanceToBoundary(again.position), 0.0);
  const auto back = dom.move(r.position, Vec3(-1.0, 0, 0));
  EXPECT_NEAR(back.position(0), r.position(0) - 1.0, 1e-9);
  // Virtual particle: the closest boundary point, only within reach.
  EXPECT_TRUE(dom.hasVirtualParticles());
  std::vector<Vec3> v;
  dom.virtualParticles(Vec3(4.8, 2.0, 0), 0.5, v);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR((v[0] - Vec3(5.0, 2.0, 0)).norm(), 0.0, 1e-12);
  dom.virtualParticles(Vec3(2.5, 2.5, 0), 0.5, v);
  EXPECT_TRUE(v.empty());
  // A closed mesh has none.
  EXPECT_FALSE(domainOf(pssm::testing::icosphere(4)).hasVirtualParticles());
}

TEST(MeshSurfaceDomain, NormalJacobianMatchesFiniteDifferencesInsideAFace) {
  const TriangleMesh m = pssm::testing::jitteredSphere(8, 0.25, 3, 1.5);
  const MeshSurfaceDomain dom = domainOf(m);
  const auto& M = dom.mesh();
  const double h = 1e-6;
  double worst = 0;
  for (int f = 0; f < M.numFaces(); f += 17) {
    const Vec3 a = M.V.row(M.F(f, 0)), b = M.V.row(M.F(f, 1)), c = M.V.row(M.F(f, 2));
    const Vec3 x = 0.3 * a + 0.3 * b + 0.4 * c;
    const Eigen::Matrix3d J = dom.normalJacobian(x);
    for (const Vec3& t : {Vec3((b - a).normalized()), Vec3((c - a).normalized())}) {
      const Vec3 fd = (dom.normal(x + h * t) - dom.normal(x - h * t)) / (2 * h);
      worst = std::max(worst, (J * t - fd).norm());
      EXPECT_LT((J * t - fd).norm(), 1e-6) << "face " << f;
    }
  }
  std::cout << "[measure] normal Jacobian vs finite differences: worst " << worst << "\n";
}

TEST(MeshSurfaceDomain, CurvaturesOfASphereAndACylinder) {
  const MeshSurfaceDomain sphere = domainOf(pssm::testing::icosphere(12, 2.0));
  const MeshSurfaceDomain cyl = domainOf(pssm::testing::cylinder(64, 32, 1.5, 8.0));
  std::mt19937_64 rng(9);
  double ws = 0, wc1 = 0, wc2 = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 u = randomUnit(rng);
    const auto k = sphere.principalCurvatures(sphere.project(Vec3(3 * u)));
    ws = std::max({ws, std::abs(k(0) - 0.5), std::abs(k(1) - 0.5)});
    // The cylinder away from its open ends (the one-ring smoothing reaches the rims).
    const Vec3 q = cyl.project(Vec3(2 * u(0), 2 * u(1), 4.0 + 2.0 * u(2)));
    const auto kc = cyl.principalCurvatures(q);
    wc1 = std::max(wc1, std::abs(kc(0) - 1 / 1.5));
    wc2 = std::max(wc2, std::abs(kc(1)));
  }
  std::cout << "[measure] curvature: sphere r=2 worst |k - 0.5| " << ws << "; cylinder r=1.5 worst |k1 - 0.667| "
            << wc1 << ", |k2| " << wc2 << "\n";
  EXPECT_LT(ws, 0.025);
  EXPECT_LT(wc1, 0.035);
  EXPECT_LT(wc2, 0.035);
  EXPECT_NEAR(sphere.curvatureMagnitude(Vec3(0, 0, 2)), 0.5 * std::sqrt(2.0), 0.04);
}

TEST(MeshSurfaceDomain, ZeroAreaAndDuplicateFacesAreDroppedWithAWarning) {
  TriangleMesh m = pssm::testing::icosphere(4);
  const int nf = m.numFaces();
  m.F.conservativeResize(nf + 2, 3);
  m.F.row(nf) << m.F(0, 0), m.F(0, 0), m.F(0, 1);  // repeats a vertex
  m.F.row(nf + 1) = m.F.row(5);                     // duplicate
  // A collinear (zero-area) face on three new vertices.
  const int nv = m.numVertices();
  m.V.conservativeResize(nv + 3, 3);
  m.V.row(nv) << 0, 0, 0;
  m.V.row(nv + 1) << 0.1, 0, 0;
  m.V.row(nv + 2) << 0.2, 0, 0;
  m.F.conservativeResize(nf + 3, 3);
  m.F.row(nf + 2) << nv, nv + 1, nv + 2;
  ScopedLogCapture log;
  const MeshSurfaceDomain dom = domainOf(m, "degenerate.ply");
  EXPECT_EQ(dom.repair().removedDegenerateFaces, 2);
  EXPECT_EQ(dom.repair().removedDuplicateFaces, 1);
  EXPECT_EQ(dom.repair().removedUnreferencedVertices, 3);
  EXPECT_EQ(dom.mesh().numFaces(), nf);
  EXPECT_NE(log.text().find("degenerate.ply"), std::string::npos) << log.text();
}

TEST(MeshSurfaceDomain, NonManifoldEdgesAndNonFiniteVerticesAreRefusedNamingTheMesh) {
  TriangleMesh m = pssm::testing::planeGrid(4, 4.0, 0.0, 1);
  const int nv = m.numVertices();
  m.V.conservativeResize(nv + 1, 3);
  m.V.row(nv) << 1.5, 1.5, 1.0;
  const int a = m.F(10, 0), b = m.F(10, 1);
  m.F.conservativeResize(m.numFaces() + 1, 3);
  m.F.row(m.numFaces() - 1) << a, b, nv;  // a third face on edge (a, b)
  try {
    domainOf(m, "nonmanifold.stl");
    FAIL() << "accepted a non-manifold edge";
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("nonmanifold.stl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("non-manifold"), std::string::npos) << msg;
  }
  TriangleMesh n = pssm::testing::icosphere(3);
  n.V(4, 1) = std::nan("");
  try {
    domainOf(n, "nan.ply");
    FAIL() << "accepted a NaN vertex";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("nan.ply: vertex 4 has a non-finite coordinate"), std::string::npos) << e.what();
  }
  TriangleMesh empty;
  empty.V.resize(3, 3);
  empty.V << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  empty.F.resize(1, 3);
  empty.F << 0, 1, 2;
  EXPECT_THROW(domainOf(empty, "flat.obj"), InvalidArgument);
}

TEST(MeshSurfaceDomain, SeveralComponentsKeepTheLargestOrAreRefused) {
  const TriangleMesh small = pssm::testing::icosphere(3, 0.5), big = pssm::testing::icosphere(4, 2.0);
  TriangleMesh m;
  m.V.resize(small.numVertices() + big.numVertices(), 3);
  m.V << small.V, (big.V.rowwise() + Eigen::RowVector3d(5, 0, 0));
  m.F.resize(small.numFaces() + big.numFaces(), 3);
  m.F << small.F, (big.F.array() + small.numVertices()).matrix();
  ScopedLogCapture log;
  const MeshSurfaceDomain dom = domainOf(m, "two.vtk");
  EXPECT_EQ(dom.repair().components, 2);
  EXPECT_EQ(dom.repair().removedComponentFaces, small.numFaces());
  EXPECT_EQ(dom.mesh().numFaces(), big.numFaces());
  EXPECT_GT(dom.lowerBound()(0), 2.5);  // the big sphere, around x = 5
  EXPECT_NE(log.text().find("two.vtk"), std::string::npos);
  EXPECT_NE(log.text().find("2 connected components"), std::string::npos) << log.text();
  MeshDomainOptions strict;
  strict.keepLargestComponent = false;
  EXPECT_THROW(MeshSurfaceDomain(m, strict, "two.vtk"), InvalidArgument);
}

TEST(MeshSurfaceDomain, InconsistentAndInwardOrientationsAreMadeOutward) {
  TriangleMesh m = pssm::testing::icosphere(6, 1.0);
  for (int f = 0; f < m.numFaces(); ++f) std::swap(m.F(f, 1), m.F(f, 2));  // all inward
  for (int f = 0; f < m.numFaces(); f += 3) std::swap(m.F(f, 1), m.F(f, 2));  // a third back
  const MeshSurfaceDomain dom = domainOf(m);
  EXPECT_GT(dom.repair().flippedFaces, 0);
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p = dom.project(Vec3(2 * randomUnit(rng)));
    EXPECT_GT(dom.normal(p).dot(p.normalized()), 0.99);
  }
}

TEST(MeshSurfaceDomain, CuttingPlaneIsNeverCrossedByAMove) {
  MeshSurfaceDomain dom = domainOf(pssm::testing::icosphere(10, 2.0));
  ConstraintSet<3> cs;
  cs.planes.push_back(PlaneConstraint<3>::fromPointNormal(Vec3(0, 0, 0.5), Vec3(0, 0, 1)));  // keep z >= 0.5
  dom.setConstraints(cs);
  const Vec3 first = dom.firstParticle();
  EXPECT_TRUE(dom.isValid(first));
  EXPECT_LT(dom.locate(first).distance, 1e-12);
  std::mt19937_64 rng(2);
  Vec3 p = first;
  int shortened = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 step = dom.projectToTangent(p, 0.6 * randomUnit(rng));
    const auto r = dom.move(p, step);
    ASSERT_GE(r.position(2), 0.5) << i;
    shortened += r.status == StepStatus::Shortened;
    p = r.position;
  }
  EXPECT_GT(shortened, 0);
  for (const Vec3& s : dom.surfaceSamples(50)) EXPECT_GE(s(2), 0.5);
}
