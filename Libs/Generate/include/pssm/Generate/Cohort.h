#pragma once
// Synthetic cohorts (the dissertation's test beds): drawing the generating parameters of every
// shape from a seed, the analytic shapes, their ground-truth correspondence points and the image
// grid they are voxelized on. Writing is in CohortWriter.h. No ITK or VTK here.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pssm/Common/Types.h"
#include "pssm/Generate/Shapes.h"

namespace pssm::generate {

enum class Family { Sphere, Ellipsoid, Torus, LongitudinalTorus, BoxBump2D, BoxBump3D, CoffeeBean, Fingers2D, Fingers3D };

/// "sphere", "ellipsoid", "torus", "longitudinal_torus", "box_bump_2d", "box_bump_3d", "coffee_bean",
/// "fingers_2d", "fingers_3d".
const char* familyName(Family f);
/// Inverse of familyName; false for an unknown name.
bool familyFromName(const std::string& name, Family& out);
/// All family names separated by ", " (for messages and docs).
std::string familyNames();
inline int familyDimension(Family f) { return f == Family::BoxBump2D || f == Family::Fingers2D ? 2 : 3; }

/// Everything that determines a cohort. Defaults live in the "generate" parameter table only;
/// optionsFromParameters() fills this struct (see GenerateParameters.h).
struct GenerateOptions {
  Family family = Family::Ellipsoid;
  int count = 0;
  bool countGiven = false;  ///< count given explicitly (spheres: must then match the radii)
  std::uint64_t seed = 0;
  int groups = 1;
  std::string prefix;  ///< file name prefix; empty = family name
  int groundTruthPoints = 0;

  // grid (lists hold one value for all axes or one per axis; size/origin empty = automatic)
  std::vector<double> spacing, origin, center;
  std::vector<int> size;
  int padding = 0;      ///< voxels around the cohort's joint bounding box (automatic size)
  int supersample = 1;  ///< samples per axis and voxel; 1 = voxel centres only

  std::vector<double> sphereRadii;
  std::vector<double> radiusMin, radiusMax;  ///< ellipsoid: 3 per group

  // cross-sectional tori (Chapter 3): R = R0 + R1 t + e_R, r = r0 + r1 t + e_r, t ~ U(tMin, tMax)
  double RIntercept = 0, RSlope = 0, rIntercept = 0, rSlope = 0, tMin = 0, tMax = 1, pValue = 0.01;
  bool exactR2 = false;

  // longitudinal tori (Chapter 4)
  std::vector<int> timePoints;       ///< one value for all individuals or one per individual
  std::vector<int> timePointsRange;  ///< empty, or {min, max}: each individual draws its count
  std::vector<double> timeValues;    ///< fixed time values (first n used); empty = U(timeMin, timeMax)
  double timeMin = 0, timeMax = 1;
  std::vector<double> fixedR, fixedr;  ///< (slope, intercept) per group
  double randomEffectSd = 0, errorSd = 0;

  // box-bump
  std::vector<double> boxSize;  ///< full extents, one per axis
  double bumpRadius = 0;
  std::vector<double> bumpRange;  ///< bump centre offset ~ U(-range, range) per in-face axis

  // coffee bean
  std::vector<double> beanAxes;  ///< semi-axes A B C of the body
  int slots = 1;
  double slotLength = 0, slotDepth = 0, slotWidthMean = 0, slotWidthSd = 0, slotWidthMin = 0, ridgeGap = 0;

  // fingers (a palm with fingers, 2D and 3D); ranges are (min, max) per group, angles in degrees
  int fingerCount = 4;
  std::vector<double> palmSize;  ///< full extents x y [z]
  double palmCornerRadius = 0;   ///< 2D corner radius (3D: the half thickness)
  double fingerPitch = 0, fingerMinGap = 0, fingerBlend = 0;
  std::vector<double> fingerLength, fingerRadius, fingerCurl;  ///< 2 per group
  std::vector<double> fingerSpread, fingerAngleRange;          ///< 1 per group
};

/// Image grid shared by every shape of a cohort (identity direction). Only the first
/// `dimension` entries are used.
struct Grid {
  int dimension = 3;
  std::array<int, 3> size{{1, 1, 1}};
  std::array<double, 3> spacing{{1, 1, 1}};
  std::array<double, 3> origin{{0, 0, 0}};
  std::size_t voxelCount() const;
};

struct ShapeRecord {
  std::string name;
  int group = 0;
  int subject = -1;  ///< longitudinal: individual index; -1 otherwise
  double time = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> values;  ///< generating parameters, in Cohort::valueColumns order
  std::shared_ptr<const ImplicitShape<2>> shape2;
  std::shared_ptr<const ImplicitShape<3>> shape3;
  PointMatrix points;  ///< ground-truth correspondences (or landmarks), n x dimension; may be empty
};

struct Cohort {
  Family family = Family::Ellipsoid;
  int dimension = 3;
  Grid grid;
  std::vector<std::string> valueColumns;
  std::vector<ShapeRecord> shapes;
  bool longitudinal = false;
  bool pointsAreLandmarks = false;  ///< coffee beans: anatomical-style landmarks, not a dense param.
  /// Derived quantities worth recording (target R^2, realized R^2, F critical value, ...).
  std::vector<std::pair<std::string, std::string>> summary;
};

/// Draw every shape's parameters in a fixed order from `options.seed`, build the shapes and
/// their ground-truth points, and fix the grid. Throws InvalidArgument naming the shape when a
/// drawn shape is invalid (e.g. torus with r >= R) or does not fit an explicitly given grid.
Cohort drawCohort(const GenerateOptions& options);

/// Combined coefficient of determination of Chapter 3, equation (7), for the regressions of R and r
/// on t (each with an intercept): 1 - (SSerr_R + SSerr_r) / (SStot_R + SStot_r).
double combinedR2(const std::vector<double>& t, const std::vector<double>& R, const std::vector<double>& r);

/// Name of shape k of n: "<prefix>_<k>" with k zero-padded to at least 3 digits.
std::string shapeName(const std::string& prefix, int k, int n);
/// Group of shape k of n in `groups` consecutive blocks: k * groups / n.
inline int groupOf(int k, int n, int groups) { return static_cast<int>(static_cast<long long>(k) * groups / n); }

}  // namespace pssm::generate
