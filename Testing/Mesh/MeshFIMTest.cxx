#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <numeric>

#include "GeodesicError.h"
#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/MeshFIM.h"

namespace pssm {
namespace {

using testing::greatCircleDistances;
using testing::relativeError;

FimOptions withUpdate(LocalUpdate u) {
  FimOptions o;
  o.update = u;
  return o;
}

std::vector<double> planeDistances(const TriangleMesh& m, const Eigen::Vector3d& p) {
  std::vector<double> d(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i) d[i] = (m.V.row(i).transpose() - p).norm();
  return d;
}

TEST(MeshFIM, SphereGreatCircleBothUpdates) {
  const TriangleMesh m = testing::icosphere(32, 2.0);  // 10242 vertices
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const auto ref = greatCircleDistances(m, m.V.row(0).transpose(), 2.0);
  FimStatistics st;
  const auto planar = fim.solve(GeodesicSources::vertex(0), withUpdate(LocalUpdate::Planar), &st);
  EXPECT_TRUE(st.converged);
  EXPECT_EQ(st.touchedVertices, m.numVertices());
  const auto virt = fim.solve(GeodesicSources::vertex(0));
  const auto ep = relativeError(planar, ref, 2 * h, 0.95 * M_PI * 2);
  const auto ev = relativeError(virt, ref, 2 * h, 0.95 * M_PI * 2);
  // anchors (notes 3.4/3.5): planar ~0.9%, virtual source ~0.15% at 10k vertices
  EXPECT_LT(ep.mean, 0.012);
  EXPECT_GT(ep.mean, 0.004);  // planar FIM is first order: it cannot be near-exact here
  EXPECT_LT(ev.mean, 0.002);
  EXPECT_GT(ep.meanSigned, 0);  // the planar update overestimates near a point source
  // near field 2-8 h: planar is several percent off, virtual source well below 0.1%
  EXPECT_GT(relativeError(planar, ref, 2 * h, 8 * h).mean, 0.02);
  EXPECT_LT(relativeError(virt, ref, 2 * h, 8 * h).mean, 0.001);
}

TEST(MeshFIM, FirstOrderErrorDecreaseUnderRefinement) {
  double previous[2] = {1, 1};
  for (int n : {12, 24, 48}) {
    const TriangleMesh m = testing::icosphere(n);
    const MeshFIM fim(m);
    const double h = fim.meanEdgeLength();
    const auto ref = greatCircleDistances(m, m.V.row(3).transpose(), 1.0);
    int k = 0;
    for (LocalUpdate u : {LocalUpdate::Planar, LocalUpdate::VirtualSource}) {
      const double e = relativeError(fim.solve(GeodesicSources::vertex(3), withUpdate(u)), ref, 2 * h, 0.95 * M_PI).mean;
      if (n > 12) {
        // halving h: planar at least the O(h log 1/h) rate of a point source (measured 1.5-1.56);
        // the virtual-source update is clean first order (measured 2.06-2.1)
        EXPECT_GT(previous[k] / e, k == 0 ? 1.4 : 1.85) << "n = " << n << " update " << k;
      }
      previous[k++] = e;
    }
  }
}

TEST(MeshFIM, JitteredPlanePointAndLineSourcesAreExact) {
  const TriangleMesh m = testing::planeGrid(60, 1.0, 0.3, 11);  // most corners obtuse before splitting
  const MeshFIM fim(m);
  EXPECT_GT(fim.setupInfo().obtuseCorners, 0);
  EXPECT_GT(fim.setupInfo().splitCorners, 0);
  const double h = fim.meanEdgeLength();
  const int centre = 30 * 61 + 30;
  const auto ref = planeDistances(m, m.V.row(centre).transpose());
  const auto circ = relativeError(fim.solve(GeodesicSources::vertex(centre)), ref, 2 * h, 10);
  EXPECT_LT(circ.mean, 1e-8);  // the circular wavefront is exact for a point source on a plane
  EXPECT_LT(circ.max, 1e-6);
  const auto plan = relativeError(fim.solve(GeodesicSources::vertex(centre), withUpdate(LocalUpdate::Planar)), ref, 2 * h, 10);
  EXPECT_GT(plan.mean, 1e-3);
  // line source: the boundary x = 0 as a region; the planar update reproduces a plane wave
  std::vector<int> column;
  for (int j = 0; j <= 60; ++j) column.push_back(j * 61);
  const auto line = fim.solve(GeodesicSources::region(column));
  std::vector<double> lineRef(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i) lineRef[i] = m.V(i, 0);
  const auto el = relativeError(line, lineRef, 2 * h, 10);
  EXPECT_LT(el.mean, 5e-10);  // measured 1.8e-10
  EXPECT_LT(el.max, 5e-8);    // measured 1.9e-8
}

TEST(MeshFIM, SurfacePointSourceOnPlane) {
  const TriangleMesh m = testing::planeGrid(40, 1.0, 0.25, 5);
  const MeshFIM fim(m);
  SurfacePoint p;
  p.face = 811;
  p.bary = Eigen::Vector3d(0.2, 0.5, 0.3);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) x += p.bary[k] * m.V.row(m.F(p.face, k)).transpose();
  const auto ref = planeDistances(m, x);
  const auto d = fim.solve(GeodesicSources::point(p));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(d[m.F(p.face, k)], ref[m.F(p.face, k)], 1e-14);
  EXPECT_LT(relativeError(d, ref, 0, 10).mean, 1e-6);
}

TEST(MeshFIM, CylinderUnrolled) {
  const int nphi = 100, nz = 80;
  const double R = 1.0, H = 2.5;
  const TriangleMesh m = testing::cylinder(nphi, nz, R, H);
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const int src = 40 * nphi;  // ring 40, angle 0
  std::vector<double> ref(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i) {
    double dphi = std::atan2(m.V(i, 1), m.V(i, 0));
    if (std::abs(dphi) > 0.8 * M_PI) { ref[i] = -1; continue; }  // excluded: wrap-around
    ref[i] = std::hypot(R * dphi, m.V(i, 2) - m.V(src, 2));
  }
  // the chord-based polygon is not the smooth cylinder: compare with the unrolled polygon, whose
  // circumference is nphi chords
  const double chordScale = nphi * 2 * R * std::sin(M_PI / nphi) / (2 * M_PI * R);
  for (int i = 0; i < m.numVertices(); ++i)
    if (ref[i] > 0) {
      const double dphi = std::atan2(m.V(i, 1), m.V(i, 0));
      ref[i] = std::hypot(R * dphi * chordScale, m.V(i, 2) - m.V(src, 2));
    }
  const auto ev = relativeError(fim.solve(GeodesicSources::vertex(src)), ref, 2 * h, 100);
  const auto ep = relativeError(fim.solve(GeodesicSources::vertex(src), withUpdate(LocalUpdate::Planar)), ref, 2 * h, 100);
  EXPECT_LT(ev.mean, 2e-4);
  EXPECT_LT(ep.mean, 0.012);
  EXPECT_GT(ep.mean, 10 * ev.mean);
}

TEST(MeshFIM, ConeUnrolledSector) {
  const double alpha = 0.5;  // half-angle: unrolled sector angle 2 pi sin(alpha) ~ 0.96 pi
  const int nphi = 120, nr = 60;
  const double s0 = 1.0, s1 = 3.0;
  const TriangleMesh m = testing::cone(nphi, nr, alpha, s0, s1);
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const int src = 30 * nphi;  // ring 30 (slant 2.0), angle 0
  const double ss = s0 + (s1 - s0) * 30 / nr;
  // exact on the polygonal cone: rings are nphi-gons, so use the unrolled chord of the polygon
  const double sector = nphi * 2 * std::sin(M_PI / nphi) * std::sin(alpha);  // unrolled angle per full turn
  std::vector<double> ref(m.numVertices(), -1);
  for (int i = 0; i < m.numVertices(); ++i) {
    const double s = m.V.row(i).norm();
    const double phi = std::atan2(m.V(i, 1), m.V(i, 0));
    const double psi = std::abs(phi) / (2 * M_PI) * sector;
    if (psi > 0.8 * M_PI) continue;
    const double chord = std::sqrt(std::max(s * s + ss * ss - 2 * s * ss * std::cos(psi), 0.0));
    // the straight segment must stay on the cone (not pass the cut-out apex disk of radius s0)
    const double apexDistance = chord > 0 ? s * ss * std::sin(psi) / chord : s;
    if (apexDistance < 1.05 * s0) continue;
    ref[i] = chord;
  }
  const auto ev = relativeError(fim.solve(GeodesicSources::vertex(src)), ref, 2 * h, 100);
  EXPECT_GT(ev.count, 1000);
  EXPECT_LT(ev.mean, 2e-3);
}

TEST(MeshFIM, EquatorCurveSourceIsSecondOrder) {
  const TriangleMesh m = testing::uvSphere(59, 120);  // ring 30 of 59 is the equator
  const MeshFIM fim(m);
  std::vector<int> equator(120);
  std::iota(equator.begin(), equator.end(), 1 + 29 * 120);
  const auto d = fim.solve(GeodesicSources::region(equator));
  std::vector<double> ref(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i) ref[i] = std::abs(std::asin(std::clamp(m.V(i, 2), -1.0, 1.0)));
  EXPECT_LT(relativeError(d, ref, 2 * fim.meanEdgeLength(), 10).mean, 3e-4);  // measured 1.9e-4
}

TEST(MeshFIM, UVSphereObtuseSplittingKeepsAccuracy) {
  const TriangleMesh m = testing::uvSphere(79, 160);
  const MeshFIM fim(m);
  EXPECT_GT(fim.setupInfo().splitCorners, 0);
  EXPECT_EQ(fim.setupInfo().unsplitCorners, 0);
  const int src = 1 + 39 * 160;  // on the equator
  const auto ref = greatCircleDistances(m, m.V.row(src).transpose(), 1.0);
  const double h = fim.meanEdgeLength();
  EXPECT_LT(relativeError(fim.solve(GeodesicSources::vertex(src), withUpdate(LocalUpdate::Planar)), ref, 2 * h, 0.95 * M_PI).mean,
            0.0055);  // measured 0.41%
  EXPECT_LT(relativeError(fim.solve(GeodesicSources::vertex(src)), ref, 2 * h, 0.95 * M_PI).mean, 0.0013);  // 0.095%
}

TEST(MeshFIM, ConstantSpeedScalesTime) {
  const TriangleMesh m = testing::jitteredSphere(16, 0.35, 3);
  const MeshFIM unit(m);
  const Eigen::VectorXd speed = Eigen::VectorXd::Constant(m.numVertices(), 2.0);
  const MeshFIM fast(m, &speed);
  const auto a = unit.solve(GeodesicSources::vertex(7)), b = fast.solve(GeodesicSources::vertex(7));
  for (int i = 0; i < m.numVertices(); ++i) EXPECT_NEAR(b[i], a[i] / 2, 1e-6 * a[i] + 1e-12);
}

TEST(MeshFIM, SlowRegionIsAvoided) {
  // speed 1 on the plane except a slow strip (speed 0.1) at 0.45 < x < 0.55: a source left of the
  // strip reaches the right side later than the Euclidean distance by about 9 x strip width
  const TriangleMesh m = testing::planeGrid(50, 1.0, 0.0, 1);
  Eigen::VectorXd speed = Eigen::VectorXd::Ones(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i)
    if (m.V(i, 0) > 0.45 && m.V(i, 0) < 0.55) speed[i] = 0.1;
  const MeshFIM fim(m, &speed);
  std::vector<int> left;
  for (int j = 0; j <= 50; ++j) left.push_back(j * 51);
  const auto d = fim.solve(GeodesicSources::region(left));
  const int rightMid = 25 * 51 + 50;
  EXPECT_GT(d[rightMid], 1.0 + 0.5);  // the strip costs at least ~5x its width extra
  const int leftMid = 25 * 51 + 20;     // x = 0.4, before the strip: unaffected
  EXPECT_NEAR(d[leftMid], 0.4, 1e-9);
}

TEST(MeshFIM, StopDistanceMatchesFullSolveInside) {
  const TriangleMesh m = testing::icosphere(24);
  const MeshFIM fim(m);
  const double dmax = 8 * fim.meanEdgeLength();
  FimOptions o;
  o.stopDistance = dmax;
  FimStatistics st;
  const auto part = fim.solve(GeodesicSources::vertex(11), o, &st);
  const auto full = fim.solve(GeodesicSources::vertex(11));
  EXPECT_LT(st.touchedVertices, m.numVertices() / 10);
  for (int i = 0; i < m.numVertices(); ++i) {
    if (full[i] <= dmax) { EXPECT_NEAR(part[i], full[i], 1e-9) << i; }
    if (full[i] > 2 * dmax) { EXPECT_TRUE(std::isinf(part[i])) << i; }
  }
}

TEST(MeshFIM, BatchIsDeterministicForAnyThreadCount) {
  const TriangleMesh m = testing::jitteredSphere(12, 0.35, 9);
  const MeshFIM fim(m);
  std::vector<GeodesicSources> sources;
  for (int s = 0; s < 9; ++s) sources.push_back(GeodesicSources::vertex(s * 131));
  SurfacePoint p;
  p.face = 17;
  p.bary = Eigen::Vector3d(0.6, 0.3, 0.1);
  sources.push_back(GeodesicSources::point(p));
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = fim.solveBatch(sources);
  omp_set_num_threads(3);
  const auto three = fim.solveBatch(sources);
  omp_set_num_threads(before);
  ASSERT_EQ(one.size(), sources.size());
  for (size_t s = 0; s < sources.size(); ++s) {
    EXPECT_TRUE(one[s] == three[s]) << s;
    EXPECT_TRUE(one[s] == fim.solve(sources[s])) << s;
  }
}

TEST(MeshFIM, InvariantToVertexRenumbering) {
  const TriangleMesh m = testing::jitteredSphere(14, 0.3, 21);
  const int n = m.numVertices();
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  uint64_t rng = 99;
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[static_cast<int>(testing::uniform01(rng) * (i + 1))]);
  TriangleMesh p = m;
  for (int i = 0; i < n; ++i) p.V.row(perm[i]) = m.V.row(i);
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) p.F(m.numFaces() - 1 - f, k) = perm[m.F(f, (k + 1) % 3)];
  const auto a = MeshFIM(m).solve(GeodesicSources::vertex(5));
  const auto b = MeshFIM(p).solve(GeodesicSources::vertex(perm[5]));
  double maxRel = 0;
  for (int i = 0; i < n; ++i)
    if (a[i] > 0) maxRel = std::max(maxRel, std::abs(b[perm[i]] - a[i]) / a[i]);
  EXPECT_LT(maxRel, 1e-3);
}

TEST(MeshFIM, EdgeGraphDijkstraOverestimatesAndDoesNotConverge) {
  double errs[2];
  int k = 0;
  for (int n : {16, 32}) {
    const TriangleMesh m = testing::icosphere(n);
    const MeshTopology topo(m);
    const auto d = edgeGraphDistance(topo, {0});
    const auto ref = greatCircleDistances(m, m.V.row(0).transpose(), 1.0);
    const auto e = relativeError(d, ref, 2 * topo.meanEdgeLength(), 0.95 * M_PI);
    EXPECT_GT(e.meanSigned, 0.05);
    errs[k++] = e.mean;
  }
  EXPECT_GT(errs[1], 0.7 * errs[0]);  // no first-order decrease
}

TEST(MeshFIM, RejectsBadInput) {
  const TriangleMesh m = testing::icosphere(4);
  const MeshFIM fim(m);
  try {
    fim.solve(GeodesicSources::vertex(m.numVertices()));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "MeshFIM: source vertex 162 is out of range (the mesh has 162 vertices)");
  }
  EXPECT_THROW(fim.solve(GeodesicSources{}), InvalidArgument);
  SurfacePoint p;
  p.face = 0;
  p.bary = Eigen::Vector3d(0.5, 0.6, -0.1);
  EXPECT_THROW(fim.solve(GeodesicSources::point(p)), InvalidArgument);
  Eigen::VectorXd speed = Eigen::VectorXd::Ones(m.numVertices());
  speed[3] = 0;
  try {
    MeshFIM bad(m, &speed);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "MeshFIM: the speed at vertex 3 is 0.000000; speeds must be finite and > 0");
  }
  // the workspace is clean after a failure: the next solve is unaffected
  EXPECT_TRUE(fim.solve(GeodesicSources::vertex(0)) == MeshFIM(m).solve(GeodesicSources::vertex(0)));
}

}  // namespace
}  // namespace pssm
