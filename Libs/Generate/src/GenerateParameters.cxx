#include "pssm/Generate/GenerateParameters.h"

#include <algorithm>
#include <cmath>

namespace pssm::generate {

namespace {

using PT = ParamType;
using Issues = std::vector<ParseIssue>;

const double kInf = std::numeric_limits<double>::infinity();

void addGeneral(ParameterTable& t) {
  t.add("family", PT::String, "ellipsoid", "Shape family: " + familyNames() + ".");
  t.add("count", PT::Int, "10",
        "Number of shapes (longitudinal_torus: number of individuals; sphere: defaults to the number of "
        "<sphere_radii>).")
      .range(1, 100000);
  t.add("seed", PT::Int, "1", "Seed of the std::mt19937_64 stream every random draw comes from.").atLeast(0);
  t.add("groups", PT::Int, "1",
        "Number of groups; shape (or individual) k of n belongs to group floor(k * groups / n). Per-group tags "
        "take one block of values per group.")
      .range(1, 100);
  t.add("output_dir", PT::Path, "", "Output directory (the --output-dir flag overrides it).");
  t.add("name_prefix", PT::String, "", "File name prefix of each shape; empty = the family name.");
  t.add("image_extension", PT::String, ".nrrd", "Segmentation format: .nrrd, .nhdr, .nii, .nii.gz, .mha or .mhd.");
  t.add("supersample", PT::Int, "1",
        "Samples per axis and voxel: 1 = the implicit function at the voxel centre decides; k > 1 = a voxel is 1 "
        "when more than half of its k^D sub-voxel centres are inside (a tie goes to the voxel centre).")
      .range(1, 8);
  t.add("spacing", PT::DoubleList, "1", "Voxel spacing in mm: one value for all axes or one per axis.")
      .range(1e-6, kInf);
  t.add("size", PT::IntList, "",
        "Image size in voxels: one value for all axes or one per axis; empty = just large enough for the whole "
        "cohort plus <padding>.")
      .range(2, 100000);
  t.add("origin", PT::DoubleList, "",
        "World position of the first voxel centre, one value per axis; empty = automatic (with <size> empty: "
        "voxel corners on the lattice through <center>, covering the cohort; with <size>: centred on <center>).");
  t.add("center", PT::DoubleList, "", "World position of each shape's centre, one value per axis; empty = 0.");
  t.add("padding", PT::Int, "4", "Voxels added on each side of the cohort's bounding box when <size> is empty.")
      .range(0, 1000);
  t.add("write_particles", PT::Bool, "1", "Write the ground-truth correspondence points (or landmarks).");
  t.add("ground_truth_points", PT::Int, "256",
        "Number of ground-truth correspondence points per shape (box_bump_3d: approximately).")
      .range(0, 1000000);
  t.add("write_meshes", PT::Bool, "0", "Also write a triangle mesh per shape (3D families).");
  t.add("mesh_extension", PT::String, ".vtk", "Mesh format: .vtk, .vtp, .ply, .stl, .obj or .off.");
  t.add("mesh_source", PT::String, "implicit",
        "Marching cubes of the analytic implicit function sampled on the grid (implicit) or of the binary "
        "segmentation at 0.5 (segmentation).");
}

void addFamilies(ParameterTable& t) {
  t.add("sphere_radii", PT::DoubleList, "8 10 12 14 16", "sphere: one sphere per radius (mm); at most 100000 radii (the limit of <count>).").range(1e-6, kInf);
  t.add("ellipsoid_radius_min", PT::DoubleList, "10 8 6",
        "ellipsoid: lower bounds of the three radii (x y z), each radius ~ U(min, max) independently; 3 values, "
        "or 3 per group.")
      .range(1e-6, kInf);
  t.add("ellipsoid_radius_max", PT::DoubleList, "16 12 9", "ellipsoid: upper bounds of the three radii (see above).")
      .range(1e-6, kInf);
  t.add("major_radius_intercept", PT::Double, "30", "torus: R = intercept + slope t + noise.").range(1e-6, kInf);
  t.add("major_radius_slope", PT::Double, "3", "torus: slope of R in t.");
  t.add("minor_radius_intercept", PT::Double, "10", "torus: r = intercept + slope t + noise.").range(1e-6, kInf);
  t.add("minor_radius_slope", PT::Double, "1", "torus: slope of r in t.");
  t.add("t_min", PT::Double, "0", "torus: explanatory variable t ~ U(t_min, t_max).");
  t.add("t_max", PT::Double, "1", "torus: upper bound of t.");
  t.add("p_value", PT::Double, "0.01",
        "torus: p-value of the F test (1 and n-2 degrees of freedom) the cohort's R^2 is built for.")
      .range(1e-12, 1 - 1e-12);
  t.add("torus_exact_r2", PT::Bool, "0",
        "torus: 0 = noise level for the expected R^2; 1 = rescale the drawn noise so the realized R^2 equals the "
        "target.");
  t.add("time_points", PT::IntList, "3",
        "longitudinal_torus: time points per individual, one value for all or one per individual.")
      .range(1, 1000);
  t.add("time_points_range", PT::IntList, "",
        "longitudinal_torus: 'min max': each individual's number of time points ~ uniform integer in [min, max] "
        "(overrides <time_points>).")
      .range(1, 1000);
  t.add("time_values", PT::DoubleList, "",
        "longitudinal_torus: fixed time values (an individual with n points uses the first n); empty = each time "
        "~ U(time_min, time_max).");
  t.add("time_min", PT::Double, "2", "longitudinal_torus: lower bound of the drawn times.");
  t.add("time_max", PT::Double, "10", "longitudinal_torus: upper bound of the drawn times.");
  t.add("fixed_effects_major", PT::DoubleList, "2 30",
        "longitudinal_torus: fixed effects (slope intercept) of R; 2 values, or 2 per group.");
  t.add("fixed_effects_minor", PT::DoubleList, "-1 15",
        "longitudinal_torus: fixed effects (slope intercept) of r; 2 values, or 2 per group.");
  t.add("random_effect_sd", PT::Double, "0.4",
        "longitudinal_torus: standard deviation of each random effect b_i (slope and intercept, R and r).")
      .atLeast(0);
  t.add("error_sd", PT::Double, "0.3", "longitudinal_torus: standard deviation of each observation error.").atLeast(0);
  t.add("box_size", PT::DoubleList, "40 24 16",
        "box_bump_2d/3d: full extents of the box (x y [z]); box_bump_2d uses the first two.")
      .range(1e-6, kInf);
  t.add("bump_radius", PT::Double, "5", "box_bump_2d/3d: radius of the bump, centred on the top face.")
      .range(1e-6, kInf);
  t.add("bump_range", PT::DoubleList, "10",
        "box_bump_2d/3d: bump centre offset ~ U(-range, range) along x (and along y for a second value, 3D).")
      .atLeast(0);
  t.add("bean_axes", PT::DoubleList, "40 25 18", "coffee_bean: semi-axes A B C of the body ellipsoid.")
      .range(1e-6, kInf);
  t.add("slots", PT::Int, "1", "coffee_bean: number of slots (1 or 2).").range(1, 2);
  t.add("slot_half_length", PT::Double, "24", "coffee_bean: semi-axis of each slot along x.").range(1e-6, kInf);
  t.add("slot_depth", PT::Double, "6", "coffee_bean: semi-axis of each slot along z (into the bean).")
      .range(1e-6, kInf);
  t.add("slot_width_mean", PT::Double, "8", "coffee_bean: slot width (full, along y) ~ N(mean, sd).")
      .range(1e-6, kInf);
  t.add("slot_width_sd", PT::Double, "2", "coffee_bean: standard deviation of the slot width.").atLeast(0);
  t.add("slot_width_min", PT::Double, "2", "coffee_bean: widths below this are drawn again.").range(1e-6, kInf);
  t.add("ridge_min_gap", PT::Double, "2", "coffee_bean: minimum ridge width between two slots (redrawn otherwise).")
      .atLeast(0);
  t.add("finger_count", PT::Int, "4", "fingers_2d/3d: number of fingers K along the palm's top edge.").range(1, 12);
  t.add("palm_size", PT::DoubleList, "90 70 20",
        "fingers_2d/3d: full extents of the palm (x y [z]); fingers_2d uses the first two. 3D: the palm is a slab "
        "whose rim is rounded with half the thickness.")
      .range(1e-6, kInf);
  t.add("palm_corner_radius", PT::Double, "8", "fingers_2d: radius of the palm's four rounded corners (3D: half the thickness).")
      .atLeast(0);
  t.add("finger_pitch", PT::Double, "16",
        "fingers_2d/3d: distance along x between the bases of neighbouring fingers (bases centred on the palm).")
      .range(1e-6, kInf);
  t.add("finger_length", PT::DoubleList, "45 65",
        "fingers_2d/3d: 'min max' of each finger's axis length (base to tip centre), drawn ~ U(min, max); 2 values, "
        "or 2 per group.")
      .range(1e-6, kInf);
  t.add("finger_radius", PT::DoubleList, "5 6.5",
        "fingers_2d/3d: 'min max' of each finger's radius (half width), ~ U(min, max); 2 values, or 2 per group.")
      .range(1e-6, kInf);
  t.add("finger_spread", PT::DoubleList, "10",
        "fingers_2d/3d: degrees between the nominal directions of neighbouring fingers (a fan around +y); one value, "
        "or one per group.");
  t.add("finger_angle_range", PT::DoubleList, "5",
        "fingers_2d/3d: each finger's angle ~ U(nominal - range, nominal + range) degrees; one value, or one per group.")
      .atLeast(0);
  t.add("finger_curl", PT::DoubleList, "0 0",
        "fingers_2d/3d: 'min max' of each finger's total in-plane bend (degrees, counterclockwise positive) from base "
        "to tip, ~ U(min, max); 2 values, or 2 per group. 0 0 = straight fingers.");
  t.add("finger_min_gap", PT::Double, "2.5",
        "fingers_2d/3d: smallest allowed distance between the surfaces of two fingers; layouts below it are drawn "
        "again.")
      .range(1e-6, kInf);
  t.add("finger_blend_radius", PT::Double, "1",
        "fingers_2d/3d: radius k of the polynomial smooth union of each finger with the palm (0 = plain union, with "
        "creases at the finger bases); at most <finger_min_gap> / 2.5.")
      .atLeast(0);
}

bool oneOf(const std::string& v, std::initializer_list<const char*> allowed) {
  for (const char* a : allowed)
    if (v == a) return true;
  return false;
}

// list of length 1 or d (or empty when allowEmpty)
void checkAxisList(const Parameters& p, const std::string& key, size_t n, int d, bool allowOne, Issues& out) {
  if (n == 0 || n == static_cast<size_t>(d) || (allowOne && n == 1)) return;
  out.push_back(p.issue(key, "tag <" + key + "> has " + std::to_string(n) + " values; expected " +
                                 (allowOne ? "1 or " : "") + std::to_string(d) + " for a " + std::to_string(d) +
                                 "D family"));
}

void checkBlocks(const Parameters& p, const std::string& key, int width, int groups, Issues& out) {
  const size_t n = p.getDoubleList(key).size();
  if (n == static_cast<size_t>(width) || n == static_cast<size_t>(width * groups)) return;
  out.push_back(p.issue(key, "tag <" + key + "> has " + std::to_string(n) + " values; expected " +
                                 std::to_string(width) + (groups > 1 ? " or " + std::to_string(width * groups) +
                                                                           " (" + std::to_string(width) + " per group)"
                                                                     : "")));
}

void checkGeneral(const Parameters& p, Family f, Issues& out) {
  const int d = familyDimension(f);
  checkAxisList(p, "spacing", p.getDoubleList("spacing").size(), d, true, out);
  if (p.getDoubleList("spacing").empty()) out.push_back(p.issue("spacing", "tag <spacing> needs a value"));
  checkAxisList(p, "size", p.getIntList("size").size(), d, true, out);
  checkAxisList(p, "origin", p.getDoubleList("origin").size(), d, false, out);
  checkAxisList(p, "center", p.getDoubleList("center").size(), d, false, out);
  if (!oneOf(p.getString("image_extension"), {".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd"}))
    out.push_back(p.issue("image_extension", "tag <image_extension> '" + p.getString("image_extension") +
                                                 "' is not one of .nrrd, .nhdr, .nii, .nii.gz, .mha, .mhd"));
  if (!oneOf(p.getString("mesh_extension"), {".vtk", ".vtp", ".ply", ".stl", ".obj", ".off"}))
    out.push_back(p.issue("mesh_extension", "tag <mesh_extension> '" + p.getString("mesh_extension") +
                                                "' is not one of .vtk, .vtp, .ply, .stl, .obj, .off"));
  if (!oneOf(p.getString("mesh_source"), {"implicit", "segmentation"}))
    out.push_back(p.issue("mesh_source", "tag <mesh_source> '" + p.getString("mesh_source") +
                                             "' is not 'implicit' or 'segmentation'"));
  if (p.getBool("write_meshes") && d == 2)
    out.push_back(p.issue("write_meshes", "tag <write_meshes>: meshes are written for 3D families only"));
  const int count = f == Family::Sphere && !p.given("count") ? static_cast<int>(p.getDoubleList("sphere_radii").size())
                                                             : p.getInt("count");
  if (p.getInt("groups") > count)
    out.push_back(p.issue("groups", "tag <groups> " + std::to_string(p.getInt("groups")) + " exceeds the " +
                                        std::to_string(count) + " shapes"));
}

// The first of `keys` the file gives (a check that involves several tags points at one of them).
std::string blame(const Parameters& p, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (p.given(k)) return k;
  return *keys.begin();
}

// Worst cases over every group's ranges, so that a valid file never needs endless redraws for
// geometric reasons the parameters alone decide.
void checkFingers(const Parameters& p, Family f, Issues& out) {
  const int d = familyDimension(f), groups = p.getInt("groups"), K = p.getInt("finger_count");
  const auto palm = p.getDoubleList("palm_size");
  if (static_cast<int>(palm.size()) < d) {
    out.push_back(p.issue("palm_size", "tag <palm_size> needs " + std::to_string(d) + " values"));
    return;
  }
  const size_t before = out.size();
  checkBlocks(p, "finger_length", 2, groups, out);
  checkBlocks(p, "finger_radius", 2, groups, out);
  checkBlocks(p, "finger_curl", 2, groups, out);
  checkBlocks(p, "finger_spread", 1, groups, out);
  checkBlocks(p, "finger_angle_range", 1, groups, out);
  if (out.size() != before) return;
  const auto length = p.getDoubleList("finger_length"), radius = p.getDoubleList("finger_radius"),
             curl = p.getDoubleList("finger_curl"), spread = p.getDoubleList("finger_spread"),
             range = p.getDoubleList("finger_angle_range");
  for (const char* key : {"finger_length", "finger_radius", "finger_curl"}) {
    const auto v = p.getDoubleList(key);
    for (size_t i = 0; i + 1 < v.size(); i += 2)
      if (v[i] > v[i + 1]) {
        out.push_back(p.issue(key, "tag <" + std::string(key) + ">: min " + formatDouble(v[i]) + " exceeds max " +
                                       formatDouble(v[i + 1])));
        return;
      }
  }
  double lMin = kInf, rMax = 0, curlMax = 0, angleMax = 0;
  for (size_t i = 0; i < length.size(); i += 2) lMin = std::min(lMin, length[i]);
  for (size_t i = 1; i < radius.size(); i += 2) rMax = std::max(rMax, radius[i]);
  for (double c : curl) curlMax = std::max(curlMax, std::fabs(c));
  for (size_t g = 0; g < spread.size() || g < range.size(); ++g) {
    const double s = spread[std::min(g, spread.size() - 1)], r = range[std::min(g, range.size() - 1)];
    angleMax = std::max(angleMax, 0.5 * (K - 1) * std::fabs(s) + r);
  }
  const double W = 0.5 * palm[0], H = 0.5 * palm[1];
  const double rho = d == 2 ? p.getDouble("palm_corner_radius") : 0.5 * palm[2];
  const double pitch = p.getDouble("finger_pitch"), gap = p.getDouble("finger_min_gap");
  if (d == 2 && !(rho < std::min(W, H)))
    out.push_back(p.issue("palm_corner_radius", "tag <palm_corner_radius> " + formatDouble(rho) +
                                                    " must be below half the smaller palm extent " +
                                                    formatDouble(std::min(W, H))));
  if (d == 3 && !(palm[2] < palm[1]))
    out.push_back(p.issue("palm_size", "tag <palm_size>: the palm's thickness " + formatDouble(palm[2]) +
                                           " must be below its height " + formatDouble(palm[1])));
  if (d == 3 && !(rMax < rho))
    out.push_back(p.issue("finger_radius", "tag <finger_radius>: a finger radius up to " + formatDouble(rMax) +
                                               " must be below the palm's half thickness " + formatDouble(rho)));
  if (!(2 * rMax < 2 * H - rho))
    out.push_back(p.issue("finger_radius", "tag <finger_radius>: a finger of radius up to " + formatDouble(rMax) +
                                               " does not fit below the palm's top edge (palm height " +
                                               formatDouble(2 * H) + ")"));
  if (angleMax + curlMax > 75) {
    const std::string key = blame(p, {"finger_angle_range", "finger_spread", "finger_curl", "finger_count"});
    out.push_back(p.issue(key,
                          "tag <" + key + ">: a finger may point " + formatDouble(angleMax + curlMax) +
                              " degrees away from +y (spread, angle range and curl together); at most 75 allowed"));
  }
  if (curlMax * M_PI / 180 * rMax > 0.5 * lMin)
    out.push_back(p.issue("finger_curl", "tag <finger_curl>: a curl of " + formatDouble(curlMax) +
                                             " degrees bends a finger of length " + formatDouble(lMin) +
                                             " tighter than twice its radius " + formatDouble(rMax)));
  const double baseGap = pitch - 2 * rMax;
  if (K > 1 && !(baseGap >= gap)) {
    const std::string key = blame(p, {"finger_pitch", "finger_radius", "finger_min_gap"});
    out.push_back(p.issue(key, "tag <" + key + ">: fingers of radius up to " + formatDouble(rMax) +
                                              " at pitch " + formatDouble(pitch) + " leave a gap of " +
                                              formatDouble(baseGap) + " at their bases, below <finger_min_gap> " +
                                              formatDouble(gap) + " (the fingers would overlap or nearly touch)"));
  }
  // the outermost finger's side crosses the palm top at base + r (1 + sin a) / cos a (a its tilt)
  const double a = std::min(angleMax, 75.0) * M_PI / 180;
  const double reach = 0.5 * (K - 1) * pitch + rMax * (1 + std::sin(a)) / std::cos(a);
  if (!(reach < W - rho)) {
    const std::string key =
        blame(p, {"finger_pitch", "finger_count", "palm_size", "finger_radius", "finger_spread", "finger_angle_range",
                  "palm_corner_radius"});
    out.push_back(p.issue(key, "tag <" + key + ">: " + std::to_string(K) + " fingers at pitch " +
                                              formatDouble(pitch) + " reach " + formatDouble(reach) +
                                              " from the palm's centre line but its straight top edge ends at " +
                                              formatDouble(W - rho) + "; widen <palm_size> or reduce the fingers"));
  }
  const double blend = p.getDouble("finger_blend_radius");
  if (!(2.5 * blend <= gap)) {
    const std::string key = blame(p, {"finger_blend_radius", "finger_min_gap"});
    out.push_back(p.issue(key, "tag <" + key + ">: <finger_blend_radius> " + formatDouble(blend) +
                                                     " exceeds <finger_min_gap> / 2.5 = " + formatDouble(gap / 2.5) +
                                                     " (neighbouring blends would meet and crease the outline)"));
  }
}

void checkFamily(const Parameters& p, Family f, Issues& out) {
  const int groups = p.getInt("groups"), count = p.getInt("count");
  switch (f) {
    case Family::Sphere: {
      const size_t n = p.getDoubleList("sphere_radii").size();
      if (n == 0) out.push_back(p.issue("sphere_radii", "tag <sphere_radii> needs at least one radius"));
      // one sphere per radius: the radii count is the shape count, with <count>'s limit
      const ParamSpec* countSpec = p.table().find("count");
      if (countSpec && double(n) > countSpec->maxValue)
        out.push_back(p.issue("sphere_radii", "tag <sphere_radii> lists " + std::to_string(n) +
                                                  " radii, more than the limit of " +
                                                  formatDouble(countSpec->maxValue) + " shapes (<count>)"));
      if (p.given("count") && static_cast<size_t>(count) != n)
        out.push_back(p.issue("count", "tag <count> is " + std::to_string(count) + " but <sphere_radii> has " +
                                           std::to_string(n) + " radii"));
      break;
    }
    case Family::Ellipsoid: {
      checkBlocks(p, "ellipsoid_radius_min", 3, groups, out);
      checkBlocks(p, "ellipsoid_radius_max", 3, groups, out);
      const auto lo = p.getDoubleList("ellipsoid_radius_min"), hi = p.getDoubleList("ellipsoid_radius_max");
      if (lo.size() == hi.size())
        for (size_t i = 0; i < lo.size(); ++i)
          if (lo[i] > hi[i]) {
            out.push_back(p.issue("ellipsoid_radius_max", "tag <ellipsoid_radius_max> value " + formatDouble(hi[i]) +
                                                              " is below the matching <ellipsoid_radius_min> " +
                                                              formatDouble(lo[i])));
            break;
          }
      break;
    }
    case Family::Torus:
      if (count < 3) out.push_back(p.issue("count", "tag <count>: the torus regression cohort needs at least 3 shapes"));
      if (!(p.getDouble("t_min") < p.getDouble("t_max")))
        out.push_back(p.issue("t_max", "tag <t_max> must be larger than <t_min>"));
      if (p.getDouble("major_radius_slope") == 0 && p.getDouble("minor_radius_slope") == 0)
        out.push_back(p.issue("major_radius_slope", "tag <major_radius_slope>: at least one radius needs a slope"));
      break;
    case Family::LongitudinalTorus: {
      const auto tp = p.getIntList("time_points"), range = p.getIntList("time_points_range");
      int most = 0;
      if (!range.empty()) {
        if (range.size() != 2 || range[0] > range[1])
          out.push_back(p.issue("time_points_range", "tag <time_points_range> needs two values 'min max' with min <= max"));
        else most = range[1];
      } else if (tp.size() != 1 && tp.size() != static_cast<size_t>(count)) {
        out.push_back(p.issue("time_points", "tag <time_points> has " + std::to_string(tp.size()) +
                                                 " values; expected 1 or one per individual (" + std::to_string(count) + ")"));
      } else {
        most = *std::max_element(tp.begin(), tp.end());
      }
      const auto tv = p.getDoubleList("time_values");
      if (!tv.empty() && static_cast<int>(tv.size()) < most)
        out.push_back(p.issue("time_values", "tag <time_values> has " + std::to_string(tv.size()) +
                                                 " values but an individual may have " + std::to_string(most) +
                                                 " time points"));
      if (tv.empty() && !(p.getDouble("time_min") < p.getDouble("time_max")))
        out.push_back(p.issue("time_max", "tag <time_max> must be larger than <time_min>"));
      checkBlocks(p, "fixed_effects_major", 2, groups, out);
      checkBlocks(p, "fixed_effects_minor", 2, groups, out);
      break;
    }
    case Family::BoxBump2D:
    case Family::BoxBump3D: {
      const int d = familyDimension(f);
      const auto box = p.getDoubleList("box_size"), range = p.getDoubleList("bump_range");
      if (static_cast<int>(box.size()) < d) {
        out.push_back(p.issue("box_size", "tag <box_size> needs " + std::to_string(d) + " values"));
        break;
      }
      if (range.empty() || static_cast<int>(range.size()) > d - 1) {
        out.push_back(p.issue("bump_range", "tag <bump_range> needs 1" + std::string(d == 3 ? " or 2 values" : " value")));
        break;
      }
      const double rho = p.getDouble("bump_radius");
      if (!(range[0] + rho < 0.5 * box[0]) || (range.size() > 1 && !(range[1] + rho < 0.5 * box[1])) ||
          !(rho < box[static_cast<size_t>(d - 1)]))
        out.push_back(p.issue("bump_range", "tag <bump_range>: the bump (radius " + formatDouble(rho) +
                                                ") would leave the top face of the box; need range + radius < half the box size"));
      break;
    }
    case Family::CoffeeBean:
      if (p.getDoubleList("bean_axes").size() != 3)
        out.push_back(p.issue("bean_axes", "tag <bean_axes> needs 3 values (A B C)"));
      break;
    case Family::Fingers2D:
    case Family::Fingers3D:
      checkFingers(p, f, out);
      break;
  }
}

ParameterTable buildTable() {
  ParameterTable t("generate", "Synthetic cohorts (pssm-generate): binary segmentations, ground-truth "
                               "correspondences and the generating parameters of each shape.");
  addGeneral(t);
  addFamilies(t);
  t.addCheck([](const Parameters& p, Issues& out) {
    Family f;
    if (!familyFromName(p.getString("family"), f)) {
      out.push_back(p.issue("family", "tag <family> '" + p.getString("family") + "' is not one of " + familyNames()));
      return;
    }
    checkGeneral(p, f, out);
    checkFamily(p, f, out);
  });
  return t;
}

}  // namespace

const ParameterTable& generateParameterTable() {
  static const ParameterTable table = buildTable();
  return table;
}

GenerateOptions generateOptions(const Parameters& p) {
  GenerateOptions o;
  if (!familyFromName(p.getString("family"), o.family))
    throw InvalidArgument("unknown family '" + p.getString("family") + "'");
  o.countGiven = p.given("count");
  o.count = o.family == Family::Sphere && !o.countGiven ? static_cast<int>(p.getDoubleList("sphere_radii").size())
                                                        : p.getInt("count");
  o.seed = static_cast<std::uint64_t>(p.getInt("seed"));
  o.groups = p.getInt("groups");
  o.prefix = p.getString("name_prefix");
  o.groundTruthPoints = p.getInt("ground_truth_points");
  o.spacing = p.getDoubleList("spacing");
  o.origin = p.getDoubleList("origin");
  o.center = p.getDoubleList("center");
  o.size = p.getIntList("size");
  o.padding = p.getInt("padding");
  o.supersample = p.getInt("supersample");
  o.sphereRadii = p.getDoubleList("sphere_radii");
  o.radiusMin = p.getDoubleList("ellipsoid_radius_min");
  o.radiusMax = p.getDoubleList("ellipsoid_radius_max");
  o.RIntercept = p.getDouble("major_radius_intercept");
  o.RSlope = p.getDouble("major_radius_slope");
  o.rIntercept = p.getDouble("minor_radius_intercept");
  o.rSlope = p.getDouble("minor_radius_slope");
  o.tMin = p.getDouble("t_min");
  o.tMax = p.getDouble("t_max");
  o.pValue = p.getDouble("p_value");
  o.exactR2 = p.getBool("torus_exact_r2");
  o.timePoints = p.getIntList("time_points");
  o.timePointsRange = p.getIntList("time_points_range");
  o.timeValues = p.getDoubleList("time_values");
  o.timeMin = p.getDouble("time_min");
  o.timeMax = p.getDouble("time_max");
  o.fixedR = p.getDoubleList("fixed_effects_major");
  o.fixedr = p.getDoubleList("fixed_effects_minor");
  o.randomEffectSd = p.getDouble("random_effect_sd");
  o.errorSd = p.getDouble("error_sd");
  o.boxSize = p.getDoubleList("box_size");
  o.bumpRadius = p.getDouble("bump_radius");
  o.bumpRange = p.getDoubleList("bump_range");
  o.beanAxes = p.getDoubleList("bean_axes");
  o.slots = p.getInt("slots");
  o.slotLength = p.getDouble("slot_half_length");
  o.slotDepth = p.getDouble("slot_depth");
  o.slotWidthMean = p.getDouble("slot_width_mean");
  o.slotWidthSd = p.getDouble("slot_width_sd");
  o.slotWidthMin = p.getDouble("slot_width_min");
  o.ridgeGap = p.getDouble("ridge_min_gap");
  o.fingerCount = p.getInt("finger_count");
  o.palmSize = p.getDoubleList("palm_size");
  o.palmCornerRadius = p.getDouble("palm_corner_radius");
  o.fingerPitch = p.getDouble("finger_pitch");
  o.fingerMinGap = p.getDouble("finger_min_gap");
  o.fingerBlend = p.getDouble("finger_blend_radius");
  o.fingerLength = p.getDoubleList("finger_length");
  o.fingerRadius = p.getDoubleList("finger_radius");
  o.fingerCurl = p.getDoubleList("finger_curl");
  o.fingerSpread = p.getDoubleList("finger_spread");
  o.fingerAngleRange = p.getDoubleList("finger_angle_range");
  return o;
}

WriteOptions writeOptions(const Parameters& p) {
  WriteOptions w;
  w.outputDir = p.getString("output_dir").empty() ? std::string() : p.getPath("output_dir");
  w.imageExtension = p.getString("image_extension");
  w.writeParticles = p.getBool("write_particles");
  w.writeMeshes = p.getBool("write_meshes");
  w.meshExtension = p.getString("mesh_extension");
  w.meshFromSegmentation = p.getString("mesh_source") == "segmentation";
  w.supersample = p.getInt("supersample");
  return w;
}

}  // namespace pssm::generate
