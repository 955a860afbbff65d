// GeodesicSurfaceDomain (issue 12, item 2): distances against exact geodesics (sphere, a folded
// strip), the offset as the gradient of d^2/2 by finite differences and along the exact geodesic
// direction, the table's range, pairs across a gap, and the optimizer's use of it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <iostream>
#include <random>

#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Particles/GeodesicSurfaceDomain.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

using namespace pssm;
using Vec3 = Eigen::Vector3d;

namespace {

// chordTolerance 0: the table's own distances (most tests measure the table and its interpolation)
std::shared_ptr<GeodesicSurfaceDomain> geodesicOf(const TriangleMesh& m, double dmax,
                                                  GeodesicInterpolation scheme = GeodesicInterpolation::Trilateration,
                                                  double chordTolerance = 0.0) {
  auto inner = std::make_shared<MeshSurfaceDomain>(m, MeshDomainOptions{}, "test mesh");
  GeodesicDomainOptions o;
  o.maxDistance = dmax;
  o.interpolation = scheme;
  o.chordTolerance = chordTolerance;
  return std::make_shared<GeodesicSurfaceDomain>(inner, inner->mesh(), o, "test mesh");
}

// A point of face f at barycentrics (interior).
Vec3 facePoint(const TriangleMesh& m, int f, const Vec3& w) {
  return w[0] * m.V.row(m.F(f, 0)).transpose() + w[1] * m.V.row(m.F(f, 1)).transpose() +
         w[2] * m.V.row(m.F(f, 2)).transpose();
}

Vec3 randomBary(uint64_t& s) {
  const double a = 0.1 + 0.8 * pssm::testing::uniform01(s), b = 0.1 + 0.8 * pssm::testing::uniform01(s);
  Vec3 w(a, b, 1.0);
  return w / w.sum();
}

double greatCircle(const Vec3& a, const Vec3& b, double r) {
  return r * std::acos(std::max(-1.0, std::min(1.0, a.normalized().dot(b.normalized()))));
}

/// A strip of width W folded into a hairpin: flat sheet z = +g/2 for s in [0, L], a half circle of
/// radius g/2 around the y axis at x = L... mapped from (s, y): the sheets face each other at gap g.
/// Geodesic distance between points at the same y is the difference of their arc parameters.
struct Hairpin {
  double L = 2.0, g = 0.1, W = 0.6;
  double arc() const { return M_PI * g / 2; }
  double total() const { return 2 * L + arc(); }
  Vec3 at(double s, double y) const {
    if (s <= L) return {s, y, g / 2};
    if (s <= L + arc()) {
      const double phi = (s - L) / (g / 2);
      return {L + (g / 2) * std::sin(phi), y, (g / 2) * std::cos(phi)};
    }
    return {L - (s - L - arc()), y, -g / 2};
  }
  TriangleMesh mesh(int ns, int ny) const {
    TriangleMesh m;
    m.V.resize((ns + 1) * (ny + 1), 3);
    for (int i = 0; i <= ns; ++i)
      for (int j = 0; j <= ny; ++j) m.V.row(i * (ny + 1) + j) = at(total() * i / ns, W * j / ny - W / 2).transpose();
    m.F.resize(2 * ns * ny, 3);
    int f = 0;
    for (int i = 0; i < ns; ++i)
      for (int j = 0; j < ny; ++j) {
        const int a = i * (ny + 1) + j, b = a + ny + 1;
        m.F.row(f++) << a, b, b + 1;
        m.F.row(f++) << a, b + 1, a + 1;
      }
    return m;
  }
};

}  // namespace

TEST(GeodesicDomain, SphereDistancesMatchGreatCircles) {
  const TriangleMesh m = pssm::testing::icosphere(24);  // mean edge about 0.05
  for (auto scheme : {GeodesicInterpolation::Trilateration, GeodesicInterpolation::TwoLayerBarycentric}) {
    auto g = geodesicOf(m, 0.8, scheme);
    EXPECT_GT(g->intrinsicRange(), 0.5);
    uint64_t s = 7;
    double worst = 0;
    int tested = 0;
    double sum = 0;
    for (int k = 0; k < 1500; ++k) {
      const int fa = int(pssm::testing::uniform01(s) * m.numFaces()), fb = int(pssm::testing::uniform01(s) * m.numFaces());
      const Vec3 a = facePoint(m, fa, randomBary(s)), b = facePoint(m, fb, randomBary(s));
      const Vec3 an = a.normalized(), bn = b.normalized();
      const double exact = greatCircle(an, bn, 1.0);
      if (exact > g->intrinsicRange() || exact < 0.15) continue;
      const double d = g->distance(a, b);
      ASSERT_TRUE(std::isfinite(d)) << "pair within the range must be in the table";
      EXPECT_GE(d, (1 - 0.015) * (a - b).norm());  // the chord, to the interpolation error
      worst = std::max(worst, std::abs(d - exact) / exact);
      sum += std::abs(d - exact) / exact;
      ++tested;
    }
    EXPECT_GT(tested, 100);
    // 3 to 16 edges apart: the polyhedral distance, FIM's error and the interpolation's
    const bool tri = scheme == GeodesicInterpolation::Trilateration;
    EXPECT_LT(worst, tri ? 0.015 : 0.03) << tested << " pairs";
    EXPECT_LT(sum / tested, tri ? 0.004 : 0.01) << tested << " pairs";
  }
}

TEST(GeodesicDomain, OffsetIsTheGradientOfHalfTheSquaredDistance) {
  const TriangleMesh m = pssm::testing::icosphere(12);
  for (auto scheme : {GeodesicInterpolation::Trilateration, GeodesicInterpolation::TwoLayerBarycentric}) {
    const bool tri = scheme == GeodesicInterpolation::Trilateration;
    auto g = geodesicOf(m, 0.8, scheme);
    uint64_t s = 11;
    int tested = 0;
    for (int k = 0; k < 400 && tested < 40; ++k) {
      const int fa = int(pssm::testing::uniform01(s) * m.numFaces()), fb = int(pssm::testing::uniform01(s) * m.numFaces());
      if (fa == fb) continue;
      const Vec3 a = facePoint(m, fa, randomBary(s)), b = facePoint(m, fb, randomBary(s));
      const Vec3 o = g->distanceOffset(a, fa, b, fb);
      if (!std::isfinite(o[0]) || greatCircle(a, b, 1.0) < 0.2) continue;
      EXPECT_NEAR(o.norm(), g->distance(a, b), 1e-12);
      // two directions inside face fa (the key stays fa: the function is smooth there)
      const Vec3 e1 = (m.V.row(m.F(fa, 1)) - m.V.row(m.F(fa, 0))).transpose().normalized();
      const Vec3 nrm = e1.cross((m.V.row(m.F(fa, 2)) - m.V.row(m.F(fa, 0))).transpose()).normalized();
      const Vec3 e2 = nrm.cross(e1);
      const double h = 1e-6;
      auto f = [&](const Vec3& t, double eps) {
        return 0.5 * g->distanceOffset(Vec3(a + eps * t), fa, b, fb).squaredNorm();
      };
      const Vec3 fd = (f(e1, h) - f(e1, -h)) / (2 * h) * e1 + (f(e2, h) - f(e2, -h)) / (2 * h) * e2;
      if (tri) {  // exact: o = x - S is grad(d^2 / 2) of the interpolated d
        EXPECT_NEAR((o - fd).norm(), 0.0, 1e-6 * (1 + fd.norm())) << "face pair " << fa << " " << fb;
      } else {    // the interpolant's gradient direction, with length d (|grad| is about 1)
        EXPECT_LT(std::acos(std::min(1.0, o.normalized().dot(fd.normalized()))), 1e-5);
        EXPECT_NEAR(fd.norm() / o.norm(), 1.0, 0.1);
      }
      EXPECT_NEAR(o.dot(nrm), 0.0, 1e-12);  // in the face plane
      ++tested;
    }
    EXPECT_GT(tested, 30);
  }
}

TEST(GeodesicDomain, OffsetPointsAlongTheGeodesicNotTheChord) {
  // across the fold of a hairpin the chord is normal to the sheet (no tangential push at all);
  // the geodesic offset points along the sheet, away from the fold
  const Hairpin hp;
  const TriangleMesh m = hp.mesh(420, 24);
  auto g = geodesicOf(m, 0.6);
  for (double ds : {0.05, 0.1, 0.2}) {
    const Vec3 a = hp.at(hp.L - ds, 0.05), b = hp.at(hp.L + hp.arc() + ds, 0.05);
    const Vec3 o = g->distanceOffset(a, b);
    EXPECT_NEAR(o.norm(), 2 * ds + hp.arc(), 0.01 * (2 * ds + hp.arc()));
    EXPECT_LT(std::acos(std::min(1.0, o.normalized().dot(-Vec3::UnitX()))), 0.01) << ds;
    EXPECT_NEAR((a - b).normalized().dot(Vec3::UnitZ()), 1.0, 1e-9);  // the chord: straight across
  }
}

TEST(GeodesicDomain, FoldedStripSeparatesTheSheetsAndCountsPairsAcrossTheGap) {
  const Hairpin hp;
  const TriangleMesh m = hp.mesh(420, 24);  // edge about 0.01 along s, 0.025 across
  auto g = geodesicOf(m, 0.6);
  // same y, opposite sheets: Euclidean gap 0.1, geodesic along the fold
  PositionsD<3> pts(4, 3);
  pts.row(0) = hp.at(hp.L - 0.2, 0.0).transpose();                        // top sheet
  pts.row(1) = hp.at(hp.L + hp.arc() + 0.2, 0.0).transpose();             // bottom, below it
  pts.row(2) = hp.at(hp.L - 0.1, 0.0).transpose();                        // top, near 0
  pts.row(3) = hp.at(0.5, 0.0).transpose();                               // far along the top
  const Vec3 a = pts.row(0).transpose(), b = pts.row(1).transpose(), c = pts.row(2).transpose();
  const double exactAB = 0.4 + hp.arc();
  EXPECT_NEAR((a - b).norm(), hp.g, 1e-9);
  EXPECT_NEAR(g->distance(a, b), exactAB, 0.01 * exactAB);
  EXPECT_NEAR(g->distance(a, c), 0.1, 1e-3);
  // kernel support 0.3: a-b and c-b are neighbours by Euclid (0.1, ~0.14) but not geodesically
  const std::vector<double> radii(4, 0.3);
  const auto euclid = g->gapInteractions(pts, radii, false);
  EXPECT_EQ(euclid.interactions, 6);     // ab, ac, bc, both ways
  EXPECT_EQ(euclid.acrossGap, 4);        // ab and bc reach across the gap
  EXPECT_EQ(euclid.acrossGapUsed, 4);    // a Euclidean run uses them
  const auto geo = g->gapInteractions(pts, radii, true);
  EXPECT_EQ(geo.acrossGap, 4);
  EXPECT_EQ(geo.acrossGapUsed, 0);       // 0.3 is within the table's range: geodesic updates
  const std::vector<double> wide(4, 0.7);  // beyond the range (0.9 * 0.6 - 2 edges): Euclidean updates
  EXPECT_EQ(g->gapInteractions(pts, wide, true).acrossGapUsed, g->gapInteractions(pts, wide, true).acrossGap);
  // the optimizer's refinement: from a, only c survives within 0.3
  std::vector<Neighbor> found{{1, 0.1}, {2, 0.1}};
  g->refineNeighbors(a, 0.3, pts, found);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].index, 2);
  EXPECT_NEAR(found[0].distance, 0.1, 1e-3);
}

TEST(GeodesicDomain, PairsBeyondTheTableAreFarAndTheRangeIsComplete) {
  const TriangleMesh m = pssm::testing::icosphere(16);
  auto g = geodesicOf(m, 0.5);
  const auto& info = g->info();
  EXPECT_EQ(info.vertices, m.numVertices());
  EXPECT_GT(info.storedPairs, 0);
  EXPECT_EQ(info.unconvergedRows, 0);
  EXPECT_NEAR(info.range, 0.9 * 0.5 - 2 * info.edge95, 1e-12);
  EXPECT_LE(info.edge95, info.maxEdge);
  EXPECT_GE(info.edge95, info.meanEdge);
  uint64_t s = 5;
  int far = 0, near = 0;
  for (int k = 0; k < 3000; ++k) {
    const int fa = int(pssm::testing::uniform01(s) * m.numFaces()), fb = int(pssm::testing::uniform01(s) * m.numFaces());
    const Vec3 a = facePoint(m, fa, randomBary(s)), b = facePoint(m, fb, randomBary(s));
    const double exact = greatCircle(a, b, 1.0);
    const Vec3 o = g->distanceOffset(a, fa, b, fb);
    if (exact < 0.97 * info.range) {
      EXPECT_TRUE(std::isfinite(o[0])) << exact;
      ++near;
    }
    if (exact > 0.6) {
      EXPECT_FALSE(std::isfinite(o[0])) << exact;
      ++far;
    }
  }
  EXPECT_GT(near, 30);
  EXPECT_GT(far, 1000);
}

TEST(GeodesicDomain, ForwardsGeometryAndRefusesBadInput) {
  const TriangleMesh m = pssm::testing::icosphere(8);
  auto inner = std::make_shared<MeshSurfaceDomain>(m, MeshDomainOptions{}, "sphere.ply");
  ConstraintSet<3> cs;
  cs.planes.push_back(PlaneConstraint<3>::fromPointNormal(Vec3::Zero(), Vec3::UnitZ()));
  inner->setConstraints(cs);
  GeodesicDomainOptions o;
  o.maxDistance = 0.5;
  GeodesicSurfaceDomain g(inner, inner->mesh(), o, "sphere.ply");
  const Vec3 x(0.3, 0.2, 0.9);
  EXPECT_EQ(g.project(x), inner->project(x));
  EXPECT_EQ(g.normal(x), inner->normal(x));
  EXPECT_EQ(g.isValid(Vec3(0, 0, -1)), inner->isValid(Vec3(0, 0, -1)));
  EXPECT_FALSE(g.isValid(Vec3(0, 0, -1)));
  EXPECT_TRUE(g.locatesPoints());
  EXPECT_FALSE(g.euclidean());
  EXPECT_EQ(g.locateKey(x), g.locateKey(x));
  EXPECT_EQ(g.locateKey(Vec3(NAN, 0, 0)), -1);
  o.maxDistance = 0;
  try {
    GeodesicSurfaceDomain bad(inner, inner->mesh(), o, "sphere.ply");
    FAIL() << "radius 0 accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sphere.ply: geodesic table radius must be positive"), std::string::npos);
  }
  o.maxDistance = 0.5;
  try {
    GeodesicSurfaceDomain bad(inner, TriangleMesh{}, o, "sphere.ply");
    FAIL() << "empty mesh accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sphere.ply: geodesic distances need a surface mesh"), std::string::npos);
  }
}

TEST(GeodesicDomain, EdgeQuantileOfAGrid) {
  // every cell: two unit edges and a diagonal per triangle -> 2/3 of the edges are 1, 1/3 are sqrt(2)
  const TriangleMesh m = pssm::testing::planeGrid(4, 4.0, 0.0, 1);
  EXPECT_DOUBLE_EQ(GeodesicSurfaceDomain::edgeQuantile(m, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(GeodesicSurfaceDomain::edgeQuantile(m, 0.95), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(GeodesicSurfaceDomain::edgeQuantile(m, 0.0), 1.0);
  EXPECT_EQ(GeodesicSurfaceDomain::edgeQuantile(TriangleMesh{}, 0.95), 0.0);
}

TEST(GeodesicDomain, ChordBelowTheToleranceTheTableAboveAndASmoothBlendBetween) {
  const TriangleMesh m = pssm::testing::icosphere(16);
  auto table = geodesicOf(m, 1.2);
  auto blended = geodesicOf(m, 1.2, GeodesicInterpolation::Trilateration, 0.02);
  uint64_t s = 5;
  int chords = 0, tables = 0, between = 0;
  for (int k = 0; k < 3000; ++k) {
    const int fa = int(pssm::testing::uniform01(s) * m.numFaces()), fb = int(pssm::testing::uniform01(s) * m.numFaces());
    if (fa == fb) continue;
    const Vec3 a = facePoint(m, fa, randomBary(s)), b = facePoint(m, fb, randomBary(s));
    const Vec3 t = table->distanceOffset(a, fa, b, fb), o = blended->distanceOffset(a, fa, b, fb);
    if (!std::isfinite(t[0])) {
      EXPECT_FALSE(std::isfinite(o[0])) << "a pair beyond the table stays far";
      continue;
    }
    const double ratio = t.norm() / (a - b).norm();
    if (ratio <= 1.02) {
      EXPECT_EQ((o - (a - b)).norm(), 0.0);
      ++chords;
    } else if (ratio >= 1.04) {
      EXPECT_EQ((o - t).norm(), 0.0);
      ++tables;
    } else {  // between the two, never outside them
      EXPECT_GE(o.norm(), (a - b).norm() * (1 - 1e-12));
      EXPECT_LE(o.norm(), t.norm() * (1 + 1e-12));
      ++between;
    }
  }
  // on the unit sphere the great circle exceeds the chord by 2% at about 0.7 rad, by 4% at 1 rad
  EXPECT_GT(chords, 100);
  EXPECT_GT(tables, 50);
  EXPECT_GT(between, 20);
  // continuity: swept from the chord side to the table side, the blended distance jumps at most
  // by the table's own jumps (trilateration is continuous inside a face, not across face edges)
  // plus the width of the band (2t of the chord) -- never by the whole table-chord difference
  const Vec3 a = facePoint(m, 0, Vec3::Constant(1.0 / 3));
  const int fa = blended->locateKey(a);
  double lastB = -1, lastT = -1;
  int steps = 0;
  for (double angle = 0.5; angle < 1.1; angle += 0.002) {
    const Vec3 axis = a.cross(Vec3::UnitZ()).normalized();
    Vec3 b;
    ASSERT_TRUE(blended->tryProject(Eigen::AngleAxisd(angle, axis) * a, b));  // on the mesh
    const int fb = blended->locateKey(b);
    const double d = blended->distanceOffset(a, fa, b, fb).norm(), dt = table->distanceOffset(a, fa, b, fb).norm();
    if (lastB >= 0) {
      EXPECT_LE(std::abs(d - lastB), std::abs(dt - lastT) + 2 * 0.02 * (a - b).norm() + 0.004) << "at " << angle;
      ++steps;
    }
    lastB = d;
    lastT = dt;
  }
  EXPECT_GT(steps, 250);
  // across a fold the detour is far beyond any tolerance: the geodesic even with t = 1
  const Hairpin hp;
  const TriangleMesh hm = hp.mesh(420, 24);
  auto fold = geodesicOf(hm, 0.6, GeodesicInterpolation::Trilateration, 1.0);
  const Vec3 p = hp.at(hp.L - 0.1, 0.05), q = hp.at(hp.L + hp.arc() + 0.1, 0.05);
  EXPECT_NEAR(fold->distance(p, q), 0.2 + hp.arc(), 0.01 * (0.2 + hp.arc()));
}

TEST(GeodesicDomain, TrilaterationOnAnIrregularMeshStaysAboveTheChordAndNearlySymmetric) {
  // an icosphere with its vertices moved by up to 40% of an edge along the surface: irregular
  // triangles, as a decimated marching-cubes surface has; the radical centre of inconsistent
  // corner distances must not give distances far below the chord or one-sided pairs
  TriangleMesh m = pssm::testing::icosphere(20);
  uint64_t s = 3;
  const double edge = (m.V.row(m.F(0, 0)) - m.V.row(m.F(0, 1))).norm();
  for (int v = 0; v < m.numVertices(); ++v) {
    Vec3 x = m.V.row(v).transpose();
    const Vec3 j(pssm::testing::uniform01(s) - 0.5, pssm::testing::uniform01(s) - 0.5, pssm::testing::uniform01(s) - 0.5);
    x = (x + 0.8 * edge * j).normalized();
    m.V.row(v) = x.transpose();
  }
  auto g = geodesicOf(m, 0.9);
  double worstBelow = 0, worstAsym = 0;
  int tested = 0;
  for (int k = 0; k < 12000; ++k) {
    const int fa = int(pssm::testing::uniform01(s) * m.numFaces()), fb = int(pssm::testing::uniform01(s) * m.numFaces());
    if (fa == fb) continue;
    const Vec3 a = facePoint(m, fa, randomBary(s)), b = facePoint(m, fb, randomBary(s));
    const double c = (a - b).norm();
    if (c < 3 * edge || c > g->intrinsicRange()) continue;
    const double ab = g->distanceOffset(a, fa, b, fb).norm(), ba = g->distanceOffset(b, fb, a, fa).norm();
    ASSERT_TRUE(std::isfinite(ab) && std::isfinite(ba));
    worstBelow = std::max(worstBelow, 1 - ab / c);
    worstAsym = std::max(worstAsym, std::abs(ab - ba) / c);
    ++tested;
  }
  std::cout << "[measure] jittered icosphere, " << tested << " pairs: worst shortfall below the chord " << worstBelow
            << ", worst asymmetry " << worstAsym << " (relative to the chord)\n";
  EXPECT_GT(tested, 500);
  EXPECT_LT(worstBelow, 0.06);  // the consistency slack (5% of the corner distances)
  EXPECT_LT(worstAsym, 0.08);
}
