// MeshFIM against CGAL's exact polyhedral geodesics (Surface_mesh_shortest_path) on generated
// meshes and on the real meshes of Testing/data/reference (hand, hemisphere; the femur is in the slow tests).
#include <gtest/gtest.h>

#include <cstdio>

#include "CgalExact.h"
#include "GeodesicError.h"
#include "MeshShapes.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/Mesh/MeshFIM.h"
#include "pssm/Mesh/MeshRepair.h"

namespace pssm {
namespace {

using testing::relativeError;

struct Result {
  double planar, virt, dijkstra;
};

Result compare(const TriangleMesh& m, int src) {
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const auto exact = testing::cgalExactDistances(m, src);
  FimOptions planar;
  planar.update = LocalUpdate::Planar;
  const auto dp = fim.solve(GeodesicSources::vertex(src), planar);
  const auto dv = fim.solve(GeodesicSources::vertex(src));
  const auto dj = edgeGraphDistance(MeshTopology(m), {src});
  for (size_t i = 0; i < exact.size(); ++i) EXPECT_GE(dj[i], exact[i] * (1 - 1e-9));  // paths on edges are paths
  std::printf("source %d: planar %.4f%% virtual %.4f%% dijkstra %.3f%% (obtuse %d split %d unsplit %d)\n", src,
              100 * relativeError(dp, exact, 2 * h, 1e300).mean, 100 * relativeError(dv, exact, 2 * h, 1e300).mean,
              100 * relativeError(dj, exact, 2 * h, 1e300).mean, fim.setupInfo().obtuseCorners,
              fim.setupInfo().splitCorners, fim.setupInfo().unsplitCorners);
  return {relativeError(dp, exact, 2 * h, 1e300).mean, relativeError(dv, exact, 2 * h, 1e300).mean,
          relativeError(dj, exact, 2 * h, 1e300).mean};
}

TEST(MeshCgal, JitteredIcosphere) {
  const TriangleMesh m = testing::jitteredSphere(16, 0.35, 4);
  const Result r = compare(m, 100);
  EXPECT_LT(r.virt, 0.0035);   // measured 0.23%
  EXPECT_LT(r.planar, 0.019);  // measured 1.39%
  EXPECT_GT(r.dijkstra, 0.04);
  EXPECT_LT(r.virt, r.planar);
}

TEST(MeshCgal, SurfacePointSourceMatchesExact) {
  const TriangleMesh m = testing::icosphere(12);
  SurfacePoint p;
  p.face = 333;
  p.bary = Eigen::Vector3d(0.15, 0.25, 0.6);
  const MeshFIM fim(m);
  const auto exact = testing::cgalExactDistances(m, p);
  const auto d = fim.solve(GeodesicSources::point(p));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(d[m.F(p.face, k)], exact[m.F(p.face, k)], 1e-12);
  EXPECT_LT(relativeError(d, exact, 2 * fim.meanEdgeLength(), 1e300).mean, 0.004);
}

TriangleMesh realMesh(const std::string& rel) {
  return repairMesh(readMesh(std::string(PSSM_SHARED_DATA_DIR) + "/" + rel));
}

TEST(MeshCgal, HandMesh) {
  const TriangleMesh m = realMesh("cgal/hand.off");
  for (int src : {0, 600}) {
    const Result r = compare(m, src);
    // a coarse mesh (1197 vertices) with thin fingers: measured virtual 0.73% / 1.0%, planar 2.3% / 3.4%
    EXPECT_LT(r.virt, 0.014) << src;
    EXPECT_LT(r.planar, 0.045) << src;
    EXPECT_LT(r.virt, r.planar) << src;
  }
}

TEST(MeshCgal, OpenHemisphereMesh) {
  const TriangleMesh m = realMesh("shapeworks/hemisphere/hemisphere00.ply");
  const Result r = compare(m, 10);
  EXPECT_LT(r.virt, 0.004);    // measured 0.26%
  EXPECT_LT(r.planar, 0.025);  // measured 1.85%
}

}  // namespace
}  // namespace pssm
