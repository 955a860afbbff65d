// The done-when accuracy: mean relative error vs exact < 0.5% on an icosphere of ~40k
// vertices and < 1% on the femur, over vertices beyond two edge lengths from the source.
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

TEST(MeshSlow, Icosphere40kAgainstExactAndAnalytic) {
  const TriangleMesh m = testing::icosphere(64);  // 40962 vertices
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const auto exact = testing::cgalExactDistances(m, 0);
  const auto analytic = testing::greatCircleDistances(m, m.V.row(0).transpose(), 1.0);
  FimOptions planar;
  planar.update = LocalUpdate::Planar;
  const auto dv = fim.solve(GeodesicSources::vertex(0));
  const auto dp = fim.solve(GeodesicSources::vertex(0), planar);
  const double ev = relativeError(dv, exact, 2 * h, 1e300).mean, ep = relativeError(dp, exact, 2 * h, 1e300).mean;
  std::printf("icosphere 40962: vs exact virtual %.4f%% planar %.4f%%; near field [2,8)h virtual %.4f%% planar %.4f%%\n",
              100 * ev, 100 * ep, 100 * relativeError(dv, exact, 2 * h, 8 * h).mean,
              100 * relativeError(dp, exact, 2 * h, 8 * h).mean);
  EXPECT_LT(ev, 0.005);
  EXPECT_LT(ev, 0.0012);  // measured 0.07%
  EXPECT_LT(ep, 0.0075);  // measured ~0.55%: planar alone misses the 0.5% target
  EXPECT_LT(relativeError(dv, analytic, 2 * h, 0.95 * M_PI).mean, 0.0012);
}

TEST(MeshSlow, FemurAgainstExact) {
  const TriangleMesh m = repairMesh(readMesh(std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks/meshes/femur.ply"));
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  FimOptions planar;
  planar.update = LocalUpdate::Planar;
  for (int src : {0, 5000}) {
    const auto exact = testing::cgalExactDistances(m, src);
    const double ev = relativeError(fim.solve(GeodesicSources::vertex(src)), exact, 2 * h, 1e300).mean;
    const double ep = relativeError(fim.solve(GeodesicSources::vertex(src), planar), exact, 2 * h, 1e300).mean;
    std::printf("femur source %d: vs exact virtual %.4f%% planar %.4f%%\n", src, 100 * ev, 100 * ep);
    EXPECT_LT(ev, 0.01);
    EXPECT_LT(ev, 0.003);  // measured 0.08%
    EXPECT_LT(ep, 0.012);  // measured 0.7-0.9%
  }
}

}  // namespace
}  // namespace pssm
