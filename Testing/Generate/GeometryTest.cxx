// Voxelization and meshing of the analytic shapes: volumes, ground truth near the segmentation
// boundary, grid geometry.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "pssm/Generate/Cohort.h"
#include "pssm/Generate/CohortWriter.h"
#include "pssm/Generate/GenerateParameters.h"

using namespace pssm;
using namespace pssm::generate;

namespace {

GenerateOptions optionsFor(const std::string& family, const std::vector<std::pair<std::string, std::string>>& set = {}) {
  Parameters p(generateParameterTable());
  p.set("family", family);
  for (const auto& kv : set) p.set(kv.first, kv.second);
  return generateOptions(p);
}

double voxelVolume(const Cohort& c, size_t k, int supersample = 1) {
  const auto v = voxelize(c, k, supersample);
  double n = 0;
  for (float x : v) n += x;
  double cell = 1;
  for (int a = 0; a < c.dimension; ++a) cell *= c.grid.spacing[a];
  return n * cell;
}

// Distance from p to the nearest 0/1 transition: midpoints of axis-adjacent voxel pairs with
// different labels, searched within 3 voxels of p.
double distanceToTransition(const Cohort& c, const std::vector<float>& seg, const Eigen::VectorXd& p) {
  const Grid& g = c.grid;
  const int d = c.dimension;
  int centre[3] = {0, 0, 0};
  for (int a = 0; a < d; ++a) centre[a] = static_cast<int>(std::lround((p[a] - g.origin[a]) / g.spacing[a]));
  auto index = [&](const int* i) {
    return static_cast<size_t>(i[0]) + static_cast<size_t>(g.size[0]) * (i[1] + static_cast<size_t>(g.size[1]) * (d == 3 ? i[2] : 0));
  };
  double best = 1e300;
  const int w = 3;
  for (int dz = d == 3 ? -w : 0; dz <= (d == 3 ? w : 0); ++dz)
    for (int dy = -w; dy <= w; ++dy)
      for (int dx = -w; dx <= w; ++dx) {
        int i[3] = {centre[0] + dx, centre[1] + dy, centre[2] + dz};
        bool inside = true;
        for (int a = 0; a < d; ++a) inside = inside && i[a] >= 0 && i[a] + 1 < g.size[a];
        if (!inside) continue;
        for (int a = 0; a < d; ++a) {
          int j[3] = {i[0], i[1], i[2]};
          j[a] += 1;
          if (seg[index(i)] == seg[index(j)]) continue;
          double dist2 = 0;
          for (int b = 0; b < d; ++b) {
            const double mid = g.origin[b] + 0.5 * (i[b] + j[b]) * g.spacing[b];
            dist2 += (p[b] - mid) * (p[b] - mid);
          }
          best = std::min(best, std::sqrt(dist2));
        }
      }
  return best;
}

}  // namespace

TEST(Voxelize, EllipsoidVolumeWithinTwoPercent) {
  const Cohort c = drawCohort(optionsFor("ellipsoid", {{"count", "6"}}));
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    const auto& v = c.shapes[k].values;
    const double exact = 4.0 / 3.0 * M_PI * v[0] * v[1] * v[2];
    EXPECT_NEAR(voxelVolume(c, k), exact, 0.02 * exact) << c.shapes[k].name;
    EXPECT_NEAR(voxelVolume(c, k, 3), exact, 0.02 * exact) << c.shapes[k].name << " supersampled";
  }
}

TEST(Voxelize, TorusVolumeWithinTwoPercent) {
  const Cohort c = drawCohort(optionsFor("torus", {{"count", "4"}, {"p_value", "0.1"}}));
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    const double R = c.shapes[k].values[1], r = c.shapes[k].values[2];
    const double exact = 2 * M_PI * M_PI * R * r * r;
    EXPECT_NEAR(voxelVolume(c, k), exact, 0.02 * exact) << c.shapes[k].name;
  }
}

TEST(Voxelize, BoxBumpAreaAndVolume) {
  const Cohort flat = drawCohort(optionsFor("box_bump_2d", {{"count", "3"}, {"spacing", "0.5"}}));
  const double area = 40.0 * 24.0 + 0.5 * M_PI * 25.0;  // box + half disc
  for (size_t k = 0; k < flat.shapes.size(); ++k) EXPECT_NEAR(voxelVolume(flat, k), area, 0.01 * area);
  const Cohort box = drawCohort(optionsFor("box_bump_3d", {{"count", "3"}}));
  const double volume = 40.0 * 24.0 * 16.0 + 2.0 / 3.0 * M_PI * 125.0;  // box + hemisphere
  for (size_t k = 0; k < box.shapes.size(); ++k) EXPECT_NEAR(voxelVolume(box, k), volume, 0.02 * volume);
}

TEST(Voxelize, GroundTruthWithinOneVoxelOfTheBoundary) {
  for (const char* family : {"sphere", "ellipsoid", "torus", "longitudinal_torus", "box_bump_2d", "box_bump_3d", "coffee_bean",
                             "fingers_2d", "fingers_3d"}) {
    const Cohort c = drawCohort(optionsFor(family, {{"count", "3"}, {"sphere_radii", "6 9 12"}, {"slots", "2"},
                                                    {"spacing", "1.25"}, {"finger_curl", "-20 20"}}));
    for (size_t k = 0; k < c.shapes.size(); ++k) {
      const auto seg = voxelize(c, k);
      const auto& pts = c.shapes[k].points;
      ASSERT_GT(pts.rows(), 0);
      double worst = 0;
      for (Eigen::Index i = 0; i < pts.rows(); ++i)
        worst = std::max(worst, distanceToTransition(c, seg, pts.row(i).transpose()));
      EXPECT_LE(worst, 1.25) << family << " " << c.shapes[k].name;
    }
  }
}

TEST(Voxelize, GridGeometryIsHonoured) {
  const Cohort c = drawCohort(optionsFor("sphere", {{"sphere_radii", "5"}, {"spacing", "0.5 0.75 1"},
                                                    {"size", "40 30 20"}, {"origin", "-9 -10 -8"}}));
  EXPECT_EQ(c.grid.size[0], 40);
  EXPECT_EQ(c.grid.size[2], 20);
  EXPECT_DOUBLE_EQ(c.grid.spacing[1], 0.75);
  EXPECT_DOUBLE_EQ(c.grid.origin[0], -9);
  EXPECT_DOUBLE_EQ(c.grid.origin[2], -8);
  const auto seg = voxelize(c, 0);
  // voxel (18, 13, 8) is world (0, -0.25, 0): inside; voxel (0, 0, 0) outside
  EXPECT_EQ(seg[18 + 40 * (13 + 30 * 8)], 1.0f);
  EXPECT_EQ(seg[0], 0.0f);
  // automatic size: a centred grid around the shape plus padding
  const Cohort a = drawCohort(optionsFor("sphere", {{"sphere_radii", "5"}, {"padding", "2"}, {"center", "10 0 0"}}));
  // corners on the lattice through the centre: [5, 15] -> cells -6..6 around 10, one spare cell
  // and 2 padding voxels each side
  EXPECT_EQ(a.grid.size[0], 12 + 4);
  EXPECT_DOUBLE_EQ(a.grid.origin[0], 10 - 7.5);
}

TEST(Mesh, MarchingCubesOfTheImplicitFunctionIsCloseToTheSurface) {
  const Cohort c = drawCohort(optionsFor("torus", {{"count", "4"}}));
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    const TriangleMesh m = contourField(c.grid, sampleImplicit(c, k), 0.0);
    double worst = 0, volume = 0;
    for (int v = 0; v < m.numVertices(); ++v) worst = std::max(worst, std::fabs(c.shapes[k].shape3->value(m.V.row(v).transpose())));
    for (int f = 0; f < m.numFaces(); ++f) {
      const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), d = m.V.row(m.F(f, 2));
      volume += a.dot(b.cross(d)) / 6;
    }
    const double R = c.shapes[k].values[1], r = c.shapes[k].values[2];
    EXPECT_LT(worst, 0.1);
    EXPECT_NEAR(volume, 2 * M_PI * M_PI * R * r * r, 0.01 * 2 * M_PI * M_PI * R * r * r);  // outward orientation
  }
}

TEST(Mesh, MarchingCubesOfTheSegmentationEnclosesTheVoxelVolume) {
  const Cohort c = drawCohort(optionsFor("ellipsoid", {{"count", "2"}}));
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    const TriangleMesh m = contourField(c.grid, voxelize(c, k), 0.5);
    double volume = 0;
    for (int f = 0; f < m.numFaces(); ++f) {
      const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), d = m.V.row(m.F(f, 2));
      volume += a.dot(b.cross(d)) / 6;
    }
    const auto& v = c.shapes[k].values;
    const double exact = 4.0 / 3.0 * M_PI * v[0] * v[1] * v[2];
    EXPECT_NEAR(volume, exact, 0.05 * exact);  // staircase surface through the voxel faces' midpoints
  }
}
