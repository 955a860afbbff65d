// The fingers_2d / fingers_3d family: ground truth on the zero level set and near the
// segmentation's boundary, area and volume against an independent estimate, gaps between
// fingers, parameter checks and invalid draws.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <queue>

#include "pssm/Common/Exceptions.h"
#include "pssm/Generate/Cohort.h"
#include "pssm/Generate/CohortWriter.h"
#include "pssm/Generate/GenerateParameters.h"
#include <random>

using namespace pssm;
using namespace pssm::generate;

namespace {

using Settings = std::vector<std::pair<std::string, std::string>>;

Parameters parametersFor(const std::string& family, const Settings& set) {
  Parameters p(generateParameterTable());
  p.set("family", family);
  for (const auto& kv : set) p.set(kv.first, kv.second);
  return p;
}

GenerateOptions optionsFor(const std::string& family, const Settings& set = {}) {
  Parameters p = parametersFor(family, set);
  std::vector<ParseIssue> issues;
  p.validate(issues, {});
  if (!issues.empty()) throw ParseError(issues);
  return generateOptions(p);
}

std::vector<std::string> issuesOf(const std::string& family, const Settings& set) {
  std::vector<std::string> out;
  std::vector<ParseIssue> issues;
  try {
    Parameters p = parametersFor(family, set);
    p.validate(issues, {});
  } catch (const ParseError& e) {  // a value out of its tag's range is refused when set
    issues = e.issues();
  }
  for (const auto& i : issues) out.push_back(i.message);
  return out;
}

double column(const Cohort& c, const ShapeRecord& r, const std::string& name) {
  for (size_t i = 0; i < c.valueColumns.size(); ++i)
    if (c.valueColumns[i] == name) return r.values[i];
  ADD_FAILURE() << "no column " << name;
  return 0;
}

std::string summary(const Cohort& c, const std::string& key) {
  for (const auto& kv : c.summary)
    if (kv.first == key) return kv.second;
  ADD_FAILURE() << "no summary " << key;
  return "";
}

// An independent model of one shape from its CSV values and the default parameters: the axis
// integrated numerically (midpoint rule) from the drawn angle and curl, the palm as a rounded
// rectangle / rounded slab, membership as a plain union (no blend).
struct Model {
  double W = 45, H = 35, T = 10, rho = 8, pitch = 16;
  int K = 4;
  struct Finger {
    std::vector<Eigen::Vector2d> axis;  // samples along the axis
    double r;
  };
  std::vector<Finger> fingers;

  Model(const Cohort& c, const ShapeRecord& s, bool flat) {
    if (!flat) rho = T;
    for (int i = 0; i < K; ++i) {
      const std::string n = std::to_string(i + 1);
      const double L = column(c, s, "finger_length_" + n), r = column(c, s, "finger_radius_" + n);
      const double a = column(c, s, "finger_angle_" + n) * M_PI / 180, curl = column(c, s, "finger_curl_" + n) * M_PI / 180;
      Finger f;
      f.r = r;
      Eigen::Vector2d p((i - 1.5) * pitch, H - r);
      const int steps = 2000;
      f.axis.push_back(p);
      for (int j = 0; j < steps; ++j) {
        const double mid = a + curl * (j + 0.5) / steps;
        p += L / steps * Eigen::Vector2d(-std::sin(mid), std::cos(mid));
        f.axis.push_back(p);
      }
      fingers.push_back(f);
    }
  }
  static double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - a - t * d).norm();
  }
  bool inPalm(const Eigen::Vector3d& p, bool flat) const {
    if (flat) {
      const double qx = std::max(std::fabs(p.x()) - (W - rho), 0.0), qy = std::max(std::fabs(p.y()) - (H - rho), 0.0);
      return std::fabs(p.x()) <= W && std::fabs(p.y()) <= H && std::hypot(qx, qy) <= rho;
    }
    const double qx = std::max(std::fabs(p.x()) - (W - T), 0.0), qy = std::max(std::fabs(p.y()) - (H - T), 0.0);
    return std::sqrt(qx * qx + qy * qy + p.z() * p.z()) <= T;
  }
  bool inFinger(const Finger& f, const Eigen::Vector3d& p) const {
    const Eigen::Vector2d q = p.head<2>();
    if (std::fabs(p.z()) > f.r) return false;
    const double inPlane = std::sqrt(f.r * f.r - p.z() * p.z());
    // coarse polyline of 20 chords (sagitta < 0.02 mm for these curls) decides unless within 0.05
    // of the radius; then the 2000 fine chords (sagitta < 1e-5 mm)
    double coarse = 1e300;
    for (size_t j = 0; j + 100 < f.axis.size(); j += 100) coarse = std::min(coarse, segmentDistance(q, f.axis[j], f.axis[j + 100]));
    if (coarse > inPlane + 0.05) return false;
    if (coarse < inPlane - 0.05) return true;
    for (size_t j = 0; j + 1 < f.axis.size(); ++j)
      if (segmentDistance(q, f.axis[j], f.axis[j + 1]) <= inPlane) return true;
    return false;
  }
  bool inside(const Eigen::Vector3d& p, bool flat) const {
    if (inPalm(p, flat)) return true;
    for (const auto& f : fingers) {
      if ((p.head<2>() - f.axis.front()).norm() > 70 + f.r) continue;  // every axis is shorter than 65
      if (inFinger(f, p)) return true;
    }
    return false;
  }
};

double voxelMeasure(const Cohort& c, size_t k) {
  const auto v = voxelize(c, k);
  double n = 0;
  for (float x : v) n += x;
  double cell = 1;
  for (int a = 0; a < c.dimension; ++a) cell *= c.grid.spacing[a];
  return n * cell;
}

// Number of 4-connected foreground components of a 2D slice restricted to rows with y > yMin.
int componentsAbove(const Cohort& c, const std::vector<float>& seg, double yMin, int zIndex) {
  const Grid& g = c.grid;
  const int nx = g.size[0], ny = g.size[1];
  const size_t offset = static_cast<size_t>(zIndex) * nx * ny;
  std::vector<char> seen(static_cast<size_t>(nx) * ny, 0);
  auto fg = [&](int x, int y) {
    return g.origin[1] + y * g.spacing[1] > yMin && seg[offset + static_cast<size_t>(y) * nx + x] > 0.5f;
  };
  int components = 0;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (!fg(x, y) || seen[static_cast<size_t>(y) * nx + x]) continue;
      ++components;
      std::queue<std::pair<int, int>> q;
      q.push({x, y});
      seen[static_cast<size_t>(y) * nx + x] = 1;
      while (!q.empty()) {
        auto [px, py] = q.front();
        q.pop();
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& d : nb) {
          const int qx = px + d[0], qy = py + d[1];
          if (qx < 0 || qy < 0 || qx >= nx || qy >= ny || !fg(qx, qy) || seen[static_cast<size_t>(qy) * nx + qx]) continue;
          seen[static_cast<size_t>(qy) * nx + qx] = 1;
          q.push({qx, qy});
        }
      }
    }
  return components;
}

}  // namespace

TEST(Fingers, GroundTruthLiesOnTheZeroLevelSet) {
  // |f| < 1e-6 * scale (scale = the palm's largest extent, 90) at every point, straight and curled
  for (const char* family : {"fingers_2d", "fingers_3d"})
    for (const char* curl : {"0 0", "-25 25"}) {
      // 1500 points: some fall into the blends at the finger bases
      const Cohort c = drawCohort(optionsFor(family, {{"count", "6"}, {"finger_curl", curl}, {"ground_truth_points", "1500"}}));
      const bool flat = c.dimension == 2;
      const long expected = std::stol(summary(c, "ground_truth_points"));
      const long candidates = std::stol(summary(c, "ground_truth_candidates"));
      if (flat) EXPECT_EQ(expected, 1500);
      else EXPECT_GE(expected, 0.9 * candidates) << curl;  // dropped ones were inside another part on some shape
      int nearBlend = 0;
      for (const auto& r : c.shapes) {
        ASSERT_EQ(r.points.rows(), expected) << family << " " << r.name;
        for (Eigen::Index i = 0; i < r.points.rows(); ++i) {
          double f, palm, finger = 1e300;
          if (flat) {
            const auto& s = dynamic_cast<const FingeredPalm<2>&>(*r.shape2);
            const Point<2> p = r.points.row(i).transpose();
            f = s.value(p), palm = s.palmValue(p);
            for (size_t k = 0; k < s.fingers().size(); ++k) finger = std::min(finger, s.fingerValue(k, p));
          } else {
            const auto& s = dynamic_cast<const FingeredPalm<3>&>(*r.shape3);
            const Point<3> p = r.points.row(i).transpose();
            f = s.value(p), palm = s.palmValue(p);
            for (size_t k = 0; k < s.fingers().size(); ++k) finger = std::min(finger, s.fingerValue(k, p));
          }
          ASSERT_LT(std::fabs(f), 1e-6 * 90) << family << " " << r.name << " point " << i;
          // on the outer surface: f = min_i smin(palm, finger_i) = 0 needs every part's value >= 0
          EXPECT_GT(palm, -1e-6) << family << " " << r.name << " point " << i;
          EXPECT_GT(finger, -1e-6) << family << " " << r.name << " point " << i;
          if (std::fabs(palm - finger) < 1.0 && std::max(palm, finger) > 1e-6) ++nearBlend;
        }
      }
      EXPECT_GT(nearBlend, 0) << family << ": no point was projected in a blend region";
    }
}

// Within one voxel of a 0/1 transition of the segmentation: Voxelize.GroundTruthWithinOneVoxelOfTheBoundary
// (GeometryTest.cxx), with curled fingers.

TEST(Fingers, AreaAndVolumeMatchAnIndependentEstimate) {
  // 2D: fine-grid sum (0.1 mm) of the plain union from the CSV values vs the voxel area at 0.5 mm;
  // the blend adds at most ~0.2 k^2 per finger corner (< 2 mm^2 in all). Bound 0.5% (measured
  // 0.04% at most, seed 1).
  const Cohort flat = drawCohort(optionsFor("fingers_2d", {{"count", "3"}, {"spacing", "0.5"}, {"finger_curl", "-15 15"}}));
  for (size_t k = 0; k < flat.shapes.size(); ++k) {
    const Model m(flat, flat.shapes[k], true);
    const double h = 0.1;
    double area = 0;
    for (double y = -36 + 0.5 * h; y < 115; y += h)
      for (double x = -60 + 0.5 * h; x < 60; x += h) area += m.inside({x, y, 0}, true) ? h * h : 0;
    const double voxels = voxelMeasure(flat, k);
    EXPECT_NEAR(voxels, area, 0.005 * area) << flat.shapes[k].name;
    EXPECT_GT(area, 6000.0);
  }
  // 3D: Monte Carlo with 200000 points in [-60, 60] x [-36, 115] x [-11, 11] (standard error about
  // 0.3%) vs the voxel volume at 1 mm. Bound 1.5% (measured 0.49% at most).
  const Cohort box = drawCohort(optionsFor("fingers_3d", {{"count", "2"}, {"finger_curl", "-15 15"}}));
  for (size_t k = 0; k < box.shapes.size(); ++k) {
    const Model m(box, box.shapes[k], false);
    std::mt19937_64 rng(42 + k);
    auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    const int N = 200000;
    int in = 0;
    for (int i = 0; i < N; ++i) {
      const double x = -60 + 120 * u(), y = -36 + 151 * u(), z = -11 + 22 * u();
      const Eigen::Vector3d p(x, y, z);
      in += m.inside(p, false) ? 1 : 0;
    }
    const double volume = 120.0 * 151.0 * 22.0 * in / N;
    EXPECT_NEAR(voxelMeasure(box, k), volume, 0.015 * volume) << box.shapes[k].name;
  }
}

TEST(Fingers, GapsAtLeastTheMinimumAndFingersNeverTouch) {
  // angles and curls wide enough that some layouts converge and are drawn again
  const Settings set = {{"count", "20"}, {"finger_curl", "-30 30"}, {"finger_angle_range", "8"}, {"spacing", "0.5"}};
  const Cohort c = drawCohort(optionsFor("fingers_2d", set));
  EXPECT_GT(std::stoi(summary(c, "finger_redraws")), 0);
  double smallest = 1e300;
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    const auto& r = c.shapes[k];
    const Model m(c, r, true);
    double shapeMin = 1e300;
    for (int i = 0; i + 1 < m.K; ++i) {
      // brute force over the axis samples (every 10th of 2001; axis spacing <= 0.33 mm, so the sampled
      // distance overestimates by < 0.01)
      double best = 1e300;
      const auto& A = m.fingers[i].axis;
      const auto& B = m.fingers[i + 1].axis;
      for (size_t a = 0; a < A.size(); a += 10)
        for (size_t b = 0; b + 10 < B.size(); b += 10) best = std::min(best, Model::segmentDistance(A[a], B[b], B[b + 10]));
      const double gap = best - m.fingers[i].r - m.fingers[i + 1].r;
      EXPECT_GE(gap, 2.5 - 1e-9) << r.name << " fingers " << i + 1 << " " << i + 2;
      shapeMin = std::min(shapeMin, gap);
    }
    EXPECT_NEAR(column(c, r, "min_gap"), shapeMin, 0.02) << r.name;
    smallest = std::min(smallest, shapeMin);
    // above the blends (palm top 35 + 2 k) the segmentation has exactly one component per finger
    EXPECT_EQ(componentsAbove(c, voxelize(c, k), 37.0, 0), 4) << r.name;
  }
  EXPECT_LT(smallest, 3.5);  // some layouts come close to the minimum
  // 3D: the same layouts' middle slice (z = 0) separates the fingers too
  const Cohort box = drawCohort(optionsFor("fingers_3d", {{"count", "4"}, {"finger_curl", "-30 30"}}));
  for (size_t k = 0; k < box.shapes.size(); ++k) {
    EXPECT_GE(column(box, box.shapes[k], "min_gap"), 2.5);
    const int z0 = static_cast<int>(std::lround(-box.grid.origin[2] / box.grid.spacing[2]));
    EXPECT_EQ(componentsAbove(box, voxelize(box, k), 37.0, z0), 4) << box.shapes[k].name;
  }
}

TEST(Fingers, DrawsStayInTheirGroupRanges) {
  const Cohort c = drawCohort(optionsFor("fingers_3d", {{"count", "20"}, {"groups", "2"},
                                                        {"finger_length", "45 50 60 65"}, {"finger_spread", "8 12"},
                                                        {"finger_curl", "0 0 5 10"}, {"ground_truth_points", "0"}}));
  for (const auto& r : c.shapes) {
    for (int i = 1; i <= 4; ++i) {
      const std::string n = std::to_string(i);
      const double L = column(c, r, "finger_length_" + n), rad = column(c, r, "finger_radius_" + n);
      const double nominal = (1.5 - (i - 1)) * (r.group == 0 ? 8 : 12);
      EXPECT_GE(L, r.group == 0 ? 45 : 60);
      EXPECT_LT(L, r.group == 0 ? 50 : 65);
      EXPECT_GE(rad, 5);
      EXPECT_LT(rad, 6.5);
      EXPECT_GE(column(c, r, "finger_angle_" + n), nominal - 5);
      EXPECT_LT(column(c, r, "finger_angle_" + n), nominal + 5);
      EXPECT_GE(column(c, r, "finger_curl_" + n), r.group == 0 ? 0 : 5);
    }
    EXPECT_EQ(r.points.rows(), 0);
  }
}

TEST(Fingers, ParameterChecksNameTheProblem) {
  auto has = [](const std::vector<std::string>& issues, const std::string& text) {
    for (const auto& i : issues)
      if (i.find(text) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(issuesOf("fingers_2d", {}).empty());
  EXPECT_TRUE(issuesOf("fingers_3d", {}).empty());
  EXPECT_TRUE(has(issuesOf("fingers_2d", {{"finger_pitch", "12"}}),
                  "tag <finger_pitch>: fingers of radius up to 6.5 at pitch 12 leave a gap of -1 at their bases, below "
                  "<finger_min_gap> 2.5 (the fingers would overlap or nearly touch)"));
  EXPECT_TRUE(has(issuesOf("fingers_2d", {{"finger_radius", "-1 5"}}), "value -1 is out of range"));
  EXPECT_TRUE(has(issuesOf("fingers_2d", {{"finger_radius", "6 5"}}), "tag <finger_radius>: min 6 exceeds max 5"));
  EXPECT_TRUE(has(issuesOf("fingers_3d", {{"finger_count", "6"}}), "its straight top edge ends at 35"));
  EXPECT_TRUE(has(issuesOf("fingers_3d", {{"palm_size", "90 70 12"}}), "must be below the palm's half thickness 6"));
  EXPECT_TRUE(has(issuesOf("fingers_2d", {{"finger_blend_radius", "2"}}), "exceeds <finger_min_gap> / 2.5 = 1"));
  EXPECT_TRUE(has(issuesOf("fingers_2d", {{"finger_angle_range", "70"}}), "at most 75 allowed"));
  EXPECT_TRUE(has(issuesOf("fingers_2d", {{"finger_length", "45"}}), "tag <finger_length> has 1 values; expected 2"));
  EXPECT_TRUE(has(issuesOf("fingers_3d", {{"palm_size", "90 20 30"}}), "the palm's thickness 30 must be below its height 20"));
}

TEST(Fingers, OneFingerHasNoGapColumn) {
  const Cohort c = drawCohort(optionsFor("fingers_2d", {{"count", "3"}, {"finger_count", "1"}}));
  EXPECT_EQ(c.valueColumns, (std::vector<std::string>{"finger_length_1", "finger_radius_1", "finger_angle_1", "finger_curl_1"}));
  for (const auto& r : c.shapes) {
    EXPECT_EQ(r.values.size(), 4u);
    EXPECT_EQ(r.points.rows(), 256);
    EXPECT_LT(std::fabs(column(c, r, "finger_angle_1")), 5.0);  // nominal 0, range 5
  }
}

TEST(Fingers, ImpossibleLayoutsNameTheShape) {
  // a converging fan (-4 degrees between neighbours, +-1 each) of fixed radius 6.5: the base gap is
  // 3, and over 45 mm or more neighbours approach by at least 45 sin 2 deg = 1.57, so every layout
  // has a gap below 2.5 (the parameters alone pass their checks)
  try {
    drawCohort(optionsFor("fingers_2d", {{"finger_radius", "6.5 6.5"}, {"finger_spread", "-4"}, {"finger_angle_range", "1"}}));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("shape fingers_2d_000: no valid finger layout in 1000 draws (last: fingers "),
              std::string::npos)
        << e.what();
  }
}

TEST(Fingers, SameSeedSameCohortDifferentSeedDifferent) {
  for (const char* family : {"fingers_2d", "fingers_3d"}) {
    const Cohort a = drawCohort(optionsFor(family, {{"seed", "3"}, {"count", "4"}}));
    const Cohort b = drawCohort(optionsFor(family, {{"seed", "3"}, {"count", "4"}}));
    const Cohort c = drawCohort(optionsFor(family, {{"seed", "4"}, {"count", "4"}}));
    for (size_t k = 0; k < a.shapes.size(); ++k) {
      EXPECT_EQ(a.shapes[k].values, b.shapes[k].values);
      EXPECT_EQ(a.shapes[k].points, b.shapes[k].points);
      EXPECT_NE(a.shapes[k].values, c.shapes[k].values);
    }
  }
}

TEST(Fingers, ReadyToUseParameterFilesDrawFifteenShapes) {
  for (const char* f : {"fingers_2d.xml", "fingers_3d.xml"}) {
    const Parameters p = parseParameterFile(std::string(PSSM_SOURCE_DIR) + "/Testing/Generate/data/" + f,
                                            generateParameterTable());
    const Cohort c = drawCohort(generateOptions(p));
    EXPECT_EQ(c.shapes.size(), 15u) << f;
    EXPECT_GT(c.shapes[0].points.rows(), 200) << f;
  }
}
