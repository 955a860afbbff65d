#pragma once
// The "optimize" parameter table (pssm-initialize, pssm-optimize) and the typed settings
// resolved from it. Tags and defaults are the reference system's v5.2 reader's (v6 and v1.4
// tags are accepted with the same meaning), plus ParticleSSM's own options (the optimizer's
// internal ones included). The table's defaults are the structs' defaults: OptimizeDefaultsTest
// compares every field of OptimizeSettings, ScheduleOptions, OptimizerOptions,
// SurfaceEntropyOptions and ImplicitDomainOptions with the table.
#include <string>
#include <vector>

#include "pssm/Common/Types.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

namespace pssm {

/// The table (built once, lives for the program).
const ParameterTable& optimizeParameterTable();

/// One cutting plane: the allowed side is normal·(x − point) ≥ 0.
struct PlaneSpec {
  Vector3 point = Vector3::Zero();
  Vector3 normal = Vector3::UnitZ();
};
/// One sphere: radius > 0 keeps particles outside, radius < 0 inside (reference convention).
struct SphereSpec {
  Vector3 center = Vector3::Zero();
  double radius = 1.0;
};

/// Geodesic particle interactions (geodesics_enabled; docs/algorithms/geodesic-interactions.md).
struct GeodesicSettings {
  bool enabled = false;
  double remeshPercent = 100;       ///< decimate the geodesic mesh to this percentage (< 100)
  double radiusFactor = 2.0;        ///< table radius in predicted final kernel supports
  int verticesPerParticle = 16;     ///< decimation target per final particle (0: never)
  std::string interpolation = "trilateration";  ///< or "two_layer"
  bool shortcutReport = false;      ///< count pairs across gaps at the end, also without geodesics
  double chordTolerance = 1.0;      ///< pairs within this of the chord use it (GeodesicDomainOptions)
};

/// Geodesic distance-to-landmark and per-vertex scalar correspondence features (dissertation Ch. 6;
/// issue 13; docs/algorithms/landmark-features.md).
struct SurfaceFeatureSettings {
  bool landmarks = false;                 ///< use_geodesic_landmark_features
  std::vector<std::string> landmarkFiles; ///< one per domain (inputs order)
  std::vector<std::string> landmarkLabels;///< labels of the rows of particle-format landmark files
  double landmarkScale = 1.0;             ///< geodesic_landmark_scale (feature units per shape-space unit)
  bool applyLog = false;                  ///< log(d + mean edge) instead of d
  bool polylines = false;                 ///< landmark_curves polyline: a label's points joined in file order
  double snapTolerance = -1;              ///< < 0: 2 x the domain's spacing
  bool faceGradient = false;              ///< feature_gradient face (default vertex)
  std::vector<std::string> meshFiles;     ///< mesh_files: the surface of each domain's features
  std::vector<std::string> attributeFiles;///< .fea files, per domain its attributes_per_domain files
  std::vector<std::string> attributePointData;  ///< point-data array names, per domain type
};

/// Everything the file layer (OptimizeRun.h) needs: the files, the domain kind, and the
/// schedule's plain options (Schedule.h), resolved and checked.
struct OptimizeSettings {
  std::string parameterFile;
  // inputs
  std::vector<std::string> inputs;       ///< domain files, shape-major (domains_per_shape per shape)
  std::vector<std::string> pointFiles;   ///< initial local particles per domain (empty = split)
  int domainsPerShape = 1;
  std::string transformFile, prefixTransformFile;
  std::string domainType = "image";      ///< DomainRegistry.h name
  ImplicitDomainOptions implicitDomain;  ///< options of "image" domains
  GeodesicSettings geodesics;
  SurfaceFeatureSettings surfaceFeatures;
  // outputs
  std::string outputDir;
  std::string outputTransformFile = "transform";
  std::string outputPointsPrefix;        ///< v1.4: also write <prefix>.<i>.lpts/.wpts
  bool saveInitSplits = true;
  int checkpointingInterval = 50;
  int keepCheckpoints = 0;
  ScheduleOptions schedule;
  // constraints, per domain (index = shape * domainsPerShape + k)
  std::vector<std::vector<PlaneSpec>> planes;
  std::vector<std::vector<SphereSpec>> spheres;
  std::vector<std::pair<int, int>> fixedLandmarks;  ///< (domain, particle)
  std::vector<int> fixedDomains;
  // correspondence attributes (the reference's mesh_based_attributes; docs/algorithms/normal-entropy.md)
  bool meshBasedAttributes = false;
  std::vector<bool> useXyz, useNormals;   ///< per domain type (empty: off)
  std::vector<int> attributesPerDomain;   ///< per domain type: per-vertex scalar (.fea) attributes
  std::vector<double> attributeScales;    ///< per attribute component, domain type by type

  int numberOfShapes() const { return domainsPerShape > 0 ? int(inputs.size()) / domainsPerShape : 0; }
  int totalDomains() const { return int(inputs.size()); }
};

/// Typed settings from validated parameters (the table's checks have already run).
OptimizeSettings optimizeSettingsFrom(const Parameters& params);

/// The inverse: a parameter file (every acted-on tag, doubles to the last digit) that
/// optimizeSettingsFrom reads back to `settings` (cutting planes: to rounding, as point + two
/// tangent points). A library user writes it to rerun the same settings with pssm-optimize.
std::string optimizeParametersXml(const OptimizeSettings& settings);

}  // namespace pssm
