#pragma once
// The "optimize" parameter table (pssm-initialize, pssm-optimize) and the typed settings
// resolved from it. Tags and defaults are the reference system's v5.2 reader's (v6 and v1.4
// tags are accepted with the same meaning); the table is the only place a default lives.
#include <string>
#include <vector>

#include "pssm/Common/Types.h"
#include "pssm/IO/Parameters.h"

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

/// Everything the setup, schedule and optimizer need, resolved and checked.
struct OptimizeSettings {
  std::string parameterFile;
  // inputs
  std::vector<std::string> inputs;       ///< distance transforms, shape-major (domains_per_shape per shape)
  std::vector<std::string> pointFiles;   ///< initial local particles per domain (empty = split)
  int domainsPerShape = 1;
  std::vector<int> numberOfParticles;    ///< per domain of a shape
  std::string transformFile, prefixTransformFile;
  // outputs
  std::string outputDir;
  std::string outputTransformFile;
  std::string outputPointsPrefix;        ///< v1.4: also write <prefix>.<i>.lpts/.wpts
  bool saveInitSplits = true;
  int checkpointingInterval = 50;
  int keepCheckpoints = 0;
  // schedule
  int processingMode = 3;
  int adaptivityMode = 0;
  double adaptivityStrength = 0.0;
  int optimizationIterations = 2000;
  int optimizationIterationsCompleted = 0;
  int iterationsPerSplit = 1000;
  double initCriterion = 1e-6, optCriterion = 1e-6;
  bool useShapeStatisticsInInit = false;
  int procrustesInterval = 3;
  bool procrustesScaling = true;
  bool procrustesRotationTranslation = true;
  bool initialAlignment = false;
  int splitPlacement = 1;  ///< 0: consensus split next to the parent, 1: coverage split
  double relativeWeighting = 1.0, initialRelativeWeighting = 0.05;
  double startingRegularization = 1000.0, endingRegularization = 1.0;
  int recomputeRegularizationInterval = 1;
  unsigned long long randomSeed = 1;
  // constraints, per domain (index = shape * domainsPerShape + k)
  std::vector<std::vector<PlaneSpec>> planes;
  std::vector<std::vector<SphereSpec>> spheres;
  std::vector<std::pair<int, int>> fixedLandmarks;  ///< (domain, particle)
  std::vector<int> fixedDomains;

  int numberOfShapes() const { return domainsPerShape > 0 ? int(inputs.size()) / domainsPerShape : 0; }
  int totalDomains() const { return int(inputs.size()); }
};

/// Typed settings from validated parameters (the table's checks have already run).
OptimizeSettings optimizeSettingsFrom(const Parameters& params);

}  // namespace pssm
