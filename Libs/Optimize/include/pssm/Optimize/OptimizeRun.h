#pragma once
// The file layer of pssm-initialize / pssm-optimize over the public Schedule (Schedule.h):
// setup (domains from the input files through DomainRegistry, constraints, transforms, initial
// particles, fixed landmarks) -> Schedule::run -> outputs in output_dir (particles, transforms,
// energy log, JSON summary, checkpoints). Resumable from its checkpoint. Library code: no
// stdout, no exit.
#include <string>
#include <vector>

#include "pssm/Optimize/OptimizeParameters.h"

namespace pssm {

struct RunOptions {
  bool initializeOnly = false;  ///< pssm-initialize: the split rounds only
  bool resume = false;          ///< continue from output_dir/checkpoint.bin
  bool showProgress = true;
  /// Stop (throwing nothing) after this many iterations in total; -1 = never. Used by tests to
  /// simulate an interrupted run; the checkpoint then holds the state to resume from.
  long stopAfterIterations = -1;
};

struct PhaseTiming {
  std::string name;
  int iterations = 0;
  double seconds = 0;
  double coverage = 0;      ///< worst domain's coverage at the phase's end (pssm/Optimize/Coverage.h)
  double coverageMean = 0;  ///< mean over domains
};

struct RunSummary {
  int dimension = 3;
  int shapes = 0, domainsPerShape = 1;
  std::vector<int> particles;  ///< per domain type
  std::vector<PhaseTiming> phases;
  double finalSamplingEnergy = 0, finalCorrespondenceEnergy = 0, finalAlpha = 0;
  long totalIterations = 0;
  double finalCoverage = 0;   ///< worst domain's coverage of the final particles
  int finalCoverageDomain = -1;
  double finalMeanSigma = 0;  ///< mean kernel width of the last iteration
  /// geodesics_enabled or geodesic_shortcut_report: per domain, the table and, on the final
  /// particles, the interactions across gaps (GeodesicSurfaceDomain::gapInteractions with each
  /// particle's neighbourhood radius of the last iteration).
  struct GeodesicDomainSummary {
    int vertices = 0;
    double tableRadius = 0, range = 0, meanEdge = 0, buildSeconds = 0;
    long long pairs = 0, lookupBytes = 0;
    long long interactions = 0, acrossGap = 0, acrossGapUsed = 0;
  };
  std::vector<GeodesicDomainSummary> geodesics;
  /// use_geodesic_landmark_features or per-vertex attributes: per domain, the feature surface,
  /// the landmarks, the largest snap distance and the set-up time (docs/algorithms/landmark-features.md).
  struct SurfaceFeatureSummary {
    int vertices = 0, faces = 0, landmarks = 0, landmarkPoints = 0, attributes = 0;
    double maxSnap = 0, setupSeconds = 0;
  };
  std::vector<SurfaceFeatureSummary> surfaceFeatures;
  long finalUpdates = 0, finalIntrinsicUpdates = 0;  ///< last iteration: updates, of those geodesic
  bool interrupted = false;  ///< stopAfterIterations reached
  std::vector<ConvergenceIssue> notConverged;  ///< solver statuses that did not hold
  std::vector<std::string> localFiles, worldFiles;
};

/// Run and write every output. `params` (the parsed file) is recorded in the checkpoint and the
/// JSON summary; `settings` = optimizeSettingsFrom(params) (possibly adjusted by the caller).
RunSummary runOptimization(const OptimizeSettings& settings, const Parameters& params,
                           const RunOptions& options = {});


}  // namespace pssm
