#include <gtest/gtest.h>

#include <cmath>

#include "GeodesicError.h"
#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/LandmarkDistance.h"

namespace pssm {
namespace {

TEST(SurfacePoint, ClosestPointOnTriangleRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closestPointBarycentric({0.2, 0.3, 5}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.2, 0.3)));
  EXPECT_TRUE(closestPointBarycentric({-1, -1, 0}, a, b, c).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(closestPointBarycentric({0.5, -2, 1}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_TRUE(closestPointBarycentric({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0, 0.5, 0.5)));
  EXPECT_TRUE(closestPointBarycentric({3, -1, 0}, a, b, c).isApprox(Eigen::Vector3d(0, 1, 0)));
}

TEST(SurfacePoint, ClosestSurfacePointOnSphere) {
  const TriangleMesh m = testing::icosphere(10);
  const Eigen::Vector3d q = Eigen::Vector3d(0.3, -0.5, 0.8).normalized() * 1.3;
  double dist = 0;
  const SurfacePoint p = closestSurfacePoint(m, q, &dist);
  const Eigen::Vector3d x = surfacePosition(m, p);
  EXPECT_NEAR(dist, (x - q).norm(), 1e-12);
  EXPECT_NEAR(dist, 0.3, 0.01);
  // no vertex is closer than the chosen surface point
  for (int i = 0; i < m.numVertices(); ++i) EXPECT_GE((m.V.row(i).transpose() - q).norm(), dist - 1e-12);
  EXPECT_THROW(checkSurfacePoint(m, SurfacePoint{m.numFaces(), {1, 0, 0}}, "x"), InvalidArgument);
}

TEST(LandmarkDistance, LandmarksOnSphereMatchGreatCircles) {
  const TriangleMesh m = testing::icosphere(24);
  const MeshFIM fim(m);
  const std::vector<Eigen::Vector3d> lms = {Eigen::Vector3d(0.2, 0.9, -0.1) * 1.05, Eigen::Vector3d(-0.7, 0.1, 0.7)};
  std::vector<SurfacePoint> placed;
  const auto fields = landmarkDistances(fim, m, lms, {}, &placed);
  ASSERT_EQ(fields.size(), 2u);
  const double h = fim.meanEdgeLength();
  for (size_t k = 0; k < lms.size(); ++k) {
    const auto ref = testing::greatCircleDistances(m, surfacePosition(m, placed[k]), 1.0);
    EXPECT_LT(testing::relativeError(fields[k], ref, 2 * h, 0.95 * M_PI).mean, 0.003);
  }
}

TEST(LandmarkDistance, PolylineAndVertexChainOnSphereEquator) {
  const TriangleMesh m = testing::uvSphere(39, 80);  // ring 20 of 39 is the equator
  const MeshFIM fim(m);
  std::vector<double> ref(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i) ref[i] = std::abs(std::asin(std::clamp(m.V(i, 2), -1.0, 1.0)));
  std::vector<int> chain;
  for (int j = 0; j < 80; ++j) chain.push_back(1 + 19 * 80 + j);
  const double h = fim.meanEdgeLength();
  EXPECT_LT(testing::relativeError(vertexChainDistance(fim, chain), ref, 2 * h, 10).mean, 1e-3);
  // the same curve as a polyline of 3D points slightly off the surface (24 points + closing)
  std::vector<Eigen::Vector3d> poly;
  for (int j = 0; j <= 24; ++j) poly.emplace_back(1.02 * std::cos(2 * M_PI * j / 24), 1.02 * std::sin(2 * M_PI * j / 24), 0);
  // chords of the 24-gon dip below the equator's circle, but stay in the z = 0 plane: the curve
  // projected to the mesh is the equator itself
  EXPECT_LT(testing::relativeError(polylineDistance(fim, m, poly), ref, 2 * h, 10).mean, 2e-3);
  EXPECT_THROW(polylineDistance(fim, m, {}), InvalidArgument);
  EXPECT_THROW(vertexChainDistance(fim, {}), InvalidArgument);
}

TEST(LandmarkDistance, TwoSlotCoffeeBeanGeodesicsAtLeastChords) {
  // parametric two-slot bean (no pssm-generate here): geodesic >= Euclidean distance from the
  // landmark, equality near it; the fields are finite on the closed surface
  const TriangleMesh m = testing::coffeeBean(49, 100, 1.6, 1.0, 0.8, 0.35, 0.12, 2);
  const MeshFIM fim(m);
  const std::vector<Eigen::Vector3d> lms = {{0, -0.35, 0.9}, {1.6, 0, 0}, {0, 0.6, -0.7}};
  std::vector<SurfacePoint> placed;
  const auto fields = landmarkDistances(fim, m, lms, {}, &placed);
  for (size_t k = 0; k < lms.size(); ++k) {
    const Eigen::Vector3d x = surfacePosition(m, placed[k]);
    int below = 0;
    for (int i = 0; i < m.numVertices(); ++i) {
      ASSERT_TRUE(std::isfinite(fields[k][i]));
      const double chord = (m.V.row(i).transpose() - x).norm();
      below += fields[k][i] < chord * (1 - 1e-3) - 1e-9;
    }
    EXPECT_EQ(below, 0) << "landmark " << k;
    double longest = 0;
    for (int c = 0; c < 3; ++c)
      longest = std::max(longest, (m.V.row(m.F(placed[k].face, c)) - m.V.row(m.F(placed[k].face, (c + 1) % 3))).norm());
    for (int c = 0; c < 3; ++c) {
      const int v = m.F(placed[k].face, c);
      EXPECT_NEAR(fields[k][v], (m.V.row(v).transpose() - x).norm(), 1e-12);
      EXPECT_LE(fields[k][v], longest);
    }
  }
  // the landmark in the groove: a point across the groove is much farther along the surface
  // than straight across (the slot's walls add length)
  const Eigen::Vector3d a(0, -0.55, 0.75), b(0, -0.15, 0.75);
  const SurfacePoint pa = closestSurfacePoint(m, a), pb = closestSurfacePoint(m, b);
  const auto across = fim.solve(GeodesicSources::point(pa));
  const int vb = m.F(pb.face, 0);
  EXPECT_GT(across[vb], 1.1 * (m.V.row(vb).transpose() - surfacePosition(m, pa)).norm());
}

}  // namespace
}  // namespace pssm
