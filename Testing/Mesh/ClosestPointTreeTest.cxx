// ClosestPointTree: the AABB hierarchy returns exactly what a scan over all primitives returns.
#include <gtest/gtest.h>

#include <random>

#include "MeshShapes.h"
#include "pssm/Mesh/ClosestPointTree.h"
#include "pssm/Mesh/SurfacePoint.h"

namespace pssm {
namespace {

TEST(ClosestPointTree, TrianglesMatchTheExhaustiveScan) {
  const TriangleMesh m = testing::jitteredSphere(10, 0.3, 4, 1.0);
  const ClosestPointTree tree(m);
  EXPECT_EQ(tree.numPrimitives(), m.numFaces());
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    double d = 0;
    const SurfacePoint s = closestSurfacePoint(m, p, &d);
    const auto h = tree.closest(p);
    EXPECT_NEAR(h.distance, d, 1e-12);
    EXPECT_NEAR((h.point - surfacePosition(m, s)).norm(), 0.0, 1e-9);
    EXPECT_NEAR((h.point - surfacePosition(m, {h.primitive, h.weights})).norm(), 0.0, 1e-12);
  }
  // Out of reach: nothing.
  EXPECT_EQ(tree.closest(Eigen::Vector3d(5, 0, 0), 1.0).primitive, -1);
  EXPECT_EQ(tree.closest(Eigen::Vector3d(5, 0, 0), 4.5).primitive >= 0, true);
}

TEST(ClosestPointTree, SegmentsMatchTheExhaustiveScan) {
  const TriangleMesh m = testing::planeGrid(12, 3.0, 0.3, 5);
  std::vector<std::array<int, 2>> segs;
  for (int f = 0; f < m.numFaces(); f += 2) segs.push_back({m.F(f, 0), m.F(f, 1)});
  const ClosestPointTree tree(m.V, segs);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 4.0);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.5 * u(rng));
    double best = 1e300;
    for (const auto& s : segs) {
      const Eigen::Vector3d a = m.V.row(s[0]), b = m.V.row(s[1]);
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
    const auto h = tree.closest(p);
    EXPECT_NEAR(h.distance, best, 1e-12);
    EXPECT_NEAR(h.weights.sum(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace pssm
