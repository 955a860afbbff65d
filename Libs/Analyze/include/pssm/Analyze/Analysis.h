#pragma once
// The pssm-analyze pipeline: read the world particles of a cohort, validate them, and compute
// PCA, parallel analysis, both evaluation definitions and the group statistics into an
// AnalysisResults; then write the tables (CSV, JSON, particle files) that R/Python users and the
// report read. docs/algorithms/pca.md, evaluation.md, group-tests.md.
#include <string>
#include <vector>

#include "pssm/Analyze/AnalysisResults.h"
#include "pssm/Analyze/Evaluation.h"
#include "pssm/Analyze/GroupStatistics.h"

namespace pssm {

/// Everything the analysis needs; built from the "analyze" parameter table by
/// analysisSettings() (AnalyzeParameters.h), or filled directly by library users.
struct AnalysisSettings {
  std::vector<std::string> pointFiles;  ///< N * domainsPerShape files, shape-major (shape 0's domains first)
  int domainsPerShape = 1;
  std::vector<std::string> groupLabels;     ///< N labels or empty
  std::vector<std::string> covariateNames;  ///< numeric covariates
  Matrix covariates;                        ///< N x covariateNames.size() or empty
  /// The explanatory variable of the time-trend analysis (docs/algorithms/time-models.md,
  /// "pssm-analyze"): N values or empty (no test), its name for the outputs, the subject of each
  /// shape (N ids or empty; an id seen twice adds the mixed-effects fit), the PCA modes the
  /// regression test uses, and the EM settings of the mixed-effects fit. The test's permutations
  /// and seed are groups.permutations and groups.seed.
  std::vector<double> explanatory;
  std::string explanatoryName;
  std::vector<std::string> subjectIds;
  int regressionModes = 2;
  int mixedEffectsIterations = 10000;
  double mixedEffectsTolerance = 1e-10;
  std::vector<std::string> meshFiles;       ///< optional, N * domainsPerShape
  std::string templateMesh;                 ///< optional
  std::string outputDir;                    ///< must be set before writing
  std::string evaluationPrimary = "standard";
  int referenceSpecificitySamples = 1000;
  EvaluationOptions evaluation;
  GroupStatisticsOptions groups;
  std::vector<double> modeSigmas = {-2, -1, 1, 2};
  int modeFiles = 5;  ///< leading modes written as particle files (each at every modeSigmas value)
  /// Correspondence error (docs/algorithms/correspondence-error.md), all optional: one
  /// ground-truth point file per shape, the particle files compared with them (the optimizer's
  /// local particles; empty = pointFiles) and per-shape transforms from the particles' frame to
  /// the ground truth's (pssm-groom's .transform.txt; empty = the same frame).
  std::vector<std::string> groundTruthFiles;
  std::vector<std::string> groundTruthPointFiles;
  std::vector<std::string> groundTruthTransforms;
  /// Where each setting came from, for messages ("analysis.xml:7"); may be empty.
  std::string source;
};

/// Reads and validates the particle files and runs every computation. Throws ParseError for bad
/// files (file and line), InvalidArgument for inconsistent input (fewer than 3 shapes, label
/// counts, a group with fewer than 2 members, all shapes identical), with a message naming the
/// file, subject or group.
AnalysisResults runAnalysis(const AnalysisSettings& settings);

/// The computations on an already assembled cohort: results.shapes, dims, particles,
/// particlesPerDomain, subjectNames and the optional groups/covariates must be set.
void analyzeCohort(AnalysisResults& results, const AnalysisSettings& settings);

/// Writes into results.outputDir (created if needed): pca_eigenvalues.csv, pca_scores.csv,
/// pca_modes.csv, analysis.json, mean_shape*.particles, modes/mode_<m>_<sigma>sd*.particles,
/// evaluation_reference.csv, evaluation_standard.csv, and with groups group_tests.csv,
/// group_<A>_vs_<B>_particles.csv and group_mean_<G>*.particles, with covariates
/// regression_tests.csv, regression_<name>.csv and regression_<name>_intercept*.particles.
/// Every file is written atomically;
/// returns the file names relative to the output directory.
std::vector<std::string> writeAnalysisTables(const AnalysisResults& results, const AnalysisSettings& settings);

}  // namespace pssm
