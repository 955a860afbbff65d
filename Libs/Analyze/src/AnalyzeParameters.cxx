#include "pssm/Analyze/AnalyzeParameters.h"

#include <algorithm>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

using PT = ParamType;

ParameterTable makeTable() {
  ParameterTable t("analyze",
                   "pssm-analyze: PCA, model evaluation (compactness, generalization, specificity), group tests and "
                   "the HTML report of a cohort's world particles.");
  t.addNoDefault("point_files", PT::PathList,
                 "World-coordinate particle files, domains_per_shape per shape, shape-major (all domains of shape 0, "
                 "then shape 1, ...).")
      .requiredTag()
      .input();
  t.add("domains_per_shape", PT::Int, "1", "Number of domains (particle files) per shape.").range(1, 1000);
  t.addNoDefault("group_ids", PT::StringList,
                 "One group label per shape (any tokens, e.g. 1 2 or control patient). Not given: no group tests "
                 "(unless the covariates file has a group column).");
  t.addNoDefault("covariates_file", PT::Path,
                 "CSV with a header row and one row per shape in point_files order (docs/conventions.md): optional "
                 "`shape` column (checked against the shapes), optional `subject` column (the individual: an id "
                 "repeated over visits), optional `group` column, other columns numeric covariates (e.g. age).")
      .input();
  t.addNoDefault("explanatory_variable", PT::DoubleList,
                 "One explanatory value (age, time) per shape, in point_files order, as pssm-optimize's tag: "
                 "regression of the leading regression_modes PCA scores on it with a permutation test "
                 "(regression.json); with a covariates_file whose subject column repeats an id, also the linear "
                 "mixed-effects fit (mixed_effects.json).");
  t.addNoDefault("explanatory_column", PT::String,
                 "Name of a numeric column of covariates_file used as the explanatory variable (instead of "
                 "explanatory_variable); its subject column, when an id repeats, adds the mixed-effects fit.");
  t.add("regression_modes", PT::Int, "2",
        "Leading PCA modes whose scores the explanatory-variable regression test uses (dissertation ch. 3 uses 2).")
      .range(1, 100000);
  t.add("mixed_effects_iterations", PT::Int, "10000",
        "Most EM iterations per coordinate of the mixed-effects fit (50 with tolerance 0 is the reference's and "
        "pssm-optimize's fixed count).")
      .range(1, 100000000);
  t.add("mixed_effects_tolerance", PT::Double, "1e-10",
        "The mixed-effects EM stops once an iteration changes sigma^2 by at most this relative amount and every "
        "D entry by at most this times sqrt(D_kk D_ll); 0 = always mixed_effects_iterations.")
      .atLeast(0);
  t.addNoDefault("mesh_files", PT::PathList,
                 "Optional surface per shape and domain (same order as point_files), used as reconstruction template; "
                 "an empty list is the same as none.")
      .input();
  t.addNoDefault("template_mesh", PT::Path,
                 "Optional template surface in the space of the mean shape, warped to the mean, modes and group means.")
      .input();
  t.addNoDefault("ground_truth_files", PT::PathList,
                 "Ground-truth point files, one per shape in point_files order (pssm-generate's <name>.particles: row "
                 "k of every file is the same parameter value). Given: the correspondence error is computed "
                 "(correspondence_error.csv, analysis.json, the report); needs domains_per_shape 1.")
      .input();
  t.addNoDefault("ground_truth_point_files", PT::PathList,
                 "Particle files compared with the ground truth, one per shape in point_files order: the optimizer's "
                 "<stem>_local.particles (the groomed frame). Not given: point_files, which is right only when "
                 "they are in the ground truth's frame.")
      .input();
  t.addNoDefault("ground_truth_transforms", PT::PathList,
                 "Optional 4x4 text transforms, one per shape, from the compared particles' frame to the ground "
                 "truth's: pssm-groom's <name>_DT.transform.txt (groomed -> original). Not given: the same frame.")
      .input();
  t.add("output_dir", PT::Path, "", "Output directory; --output-dir overrides it; empty = the current directory.");
  t.add("evaluation", PT::String, "standard",
        "Evaluation definition shown first in the report: standard (Davies/Styner) or reference (the reference "
        "system's ShapeEvaluation). Both CSV files are always written.");
  t.add("specificity_samples", PT::Int, "1000",
        "Model samples per number of modes in specificity (both definitions; the reference system uses 1000).")
      .range(2, 1000000);
  t.add("random_seed", PT::Int, "1",
        "Seed of the permutations, parallel analysis and standard specificity samples (std::mt19937_64).")
      .atLeast(0);
  t.add("permutations", PT::Int, "1000",
        "Label permutations of the global Hotelling T^2 test, and permutations of the explanatory variable in its "
        "regression test.").range(1, 10000000);
  t.add("particle_permutations", PT::Int, "1000", "Label permutations of the per-particle T^2 tests.")
      .range(1, 10000000);
  t.add("parallel_analysis_permutations", PT::Int, "100", "Permuted data sets of parallel analysis.")
      .range(1, 100000);
  t.add("parallel_analysis_percentile", PT::Double, "95",
        "Percentile of the permuted-data eigenvalues a mode must exceed (Horn's parallel analysis).")
      .range(1e-9, 100);
  t.add("mode_sigmas", PT::DoubleList, "-2 -1 1 2",
        "Mode shapes written at mean + k sqrt(lambda) u for each k listed.");
  t.add("mode_files", PT::Int, "5", "Leading modes written as particle files at each mode_sigmas value.")
      .range(0, 100000);
  t.add("report", PT::Bool, "1", "Write the HTML report (report.html) with surfaces, plots and pictures.");
  t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
    const int dps = p.getInt("domains_per_shape");
    const auto files = p.getPathList("point_files");
    if (files.size() % std::size_t(dps) != 0) {
      issues.push_back(p.issue("point_files", std::to_string(files.size()) + " files are not a multiple of "
                                              "domains_per_shape = " + std::to_string(dps)));
      return;
    }
    const std::size_t shapes = files.size() / std::size_t(dps);
    if (p.given("group_ids")) {
      const auto g = p.getStringList("group_ids");
      if (g.size() != shapes)
        issues.push_back(p.issue("group_ids", std::to_string(g.size()) + " group ids for " + std::to_string(shapes) +
                                                  " shapes in point_files (one id per shape)"));
    }
    if (p.given("mesh_files")) {
      const auto m = p.getPathList("mesh_files");
      if (!m.empty() && m.size() != files.size())
        issues.push_back(p.issue("mesh_files", std::to_string(m.size()) + " mesh files for " +
                                                   std::to_string(files.size()) + " point files (one per file)"));
    }
    if (p.given("ground_truth_files")) {
      const auto g = p.getPathList("ground_truth_files");
      if (dps != 1)
        issues.push_back(p.issue("ground_truth_files",
                                 "<ground_truth_files> needs domains_per_shape 1 (one ground-truth file per shape)"));
      else if (g.size() != shapes)
        issues.push_back(p.issue("ground_truth_files", "<ground_truth_files> lists " + std::to_string(g.size()) +
                                                           " files for " + std::to_string(shapes) +
                                                           " shapes in point_files (one per shape, same order)"));
    }
    for (const char* key : {"ground_truth_point_files", "ground_truth_transforms"}) {
      if (!p.given(key)) continue;
      const auto v = p.getPathList(key);
      const std::string tag = std::string("<") + key + ">";
      if (!p.given("ground_truth_files"))
        issues.push_back(p.issue(key, tag + " is given but <ground_truth_files> is not"));
      else if (v.size() != shapes)
        issues.push_back(p.issue(key, tag + " lists " + std::to_string(v.size()) + " files for " +
                                          std::to_string(shapes) + " shapes in point_files (one per shape, same order)"));
    }
    if (p.given("explanatory_column") && !p.given("covariates_file"))
      issues.push_back(p.issue("explanatory_column", "<explanatory_column> is given but <covariates_file> is not"));
    if (p.given("explanatory_column") && p.given("explanatory_variable"))
      issues.push_back(p.issue("explanatory_variable",
                               "both <explanatory_variable> and <explanatory_column> are given: use one"));
    if (p.given("explanatory_variable")) {
      const auto v = p.getDoubleList("explanatory_variable");
      if (v.size() != shapes)
        issues.push_back(p.issue("explanatory_variable", "<explanatory_variable> has " + std::to_string(v.size()) +
                                                             " values for " + std::to_string(shapes) +
                                                             " shapes in point_files (one per shape)"));
      else if (!v.empty() && *std::max_element(v.begin(), v.end()) == *std::min_element(v.begin(), v.end()))
        issues.push_back(p.issue("explanatory_variable", "<explanatory_variable> is constant (all " +
                                                             std::to_string(v.size()) + " values are " +
                                                             formatDouble(v.front()) + ")"));
    }
    const std::string e = p.getString("evaluation");
    if (e != "standard" && e != "reference")
      issues.push_back(p.issue("evaluation", "must be 'standard' or 'reference', got '" + e + "'"));
  });
  return t;
}

}  // namespace

const ParameterTable& analyzeParameterTable() {
  static const ParameterTable table = makeTable();
  return table;
}

AnalysisSettings analysisSettings(const Parameters& p) {
  AnalysisSettings s;
  s.pointFiles = p.getPathList("point_files");
  s.domainsPerShape = p.getInt("domains_per_shape");
  s.source = p.file();
  const std::size_t shapes = s.pointFiles.size() / std::size_t(s.domainsPerShape);
  if (p.given("group_ids")) s.groupLabels = p.getStringList("group_ids");
  if (p.given("covariates_file")) {
    const std::string csv = p.getPath("covariates_file");
    const CovariateTable t = readCovariateCsv(csv);
    std::vector<std::string> first;
    for (std::size_t i = 0; i < shapes; ++i) first.push_back(s.pointFiles[i * std::size_t(s.domainsPerShape)]);
    checkCovariateRows(t, first);
    if (p.given("explanatory_column")) {
      const ExplanatoryColumn e = explanatoryColumn(t, p.getString("explanatory_column"));
      s.explanatoryName = p.getString("explanatory_column");
      s.explanatory = e.values;
    }
    s.subjectIds = t.subjects;
    if (!t.groups.empty()) {
      if (!s.groupLabels.empty())
        throw ParseError({p.issue("group_ids", "groups are given twice: in group_ids and in the group column of " + csv)});
      s.groupLabels = t.groups;
    }
    s.covariateNames = t.names;
    s.covariates = t.values;
  }
  if (p.given("explanatory_variable")) {
    s.explanatoryName = "explanatory_variable";
    s.explanatory = p.getDoubleList("explanatory_variable");
  }
  s.regressionModes = p.getInt("regression_modes");
  s.mixedEffectsIterations = p.getInt("mixed_effects_iterations");
  s.mixedEffectsTolerance = p.getDouble("mixed_effects_tolerance");
  if (p.given("mesh_files")) s.meshFiles = p.getPathList("mesh_files");
  if (p.given("template_mesh")) s.templateMesh = p.getPath("template_mesh");
  if (p.given("ground_truth_files")) s.groundTruthFiles = p.getPathList("ground_truth_files");
  if (p.given("ground_truth_point_files")) s.groundTruthPointFiles = p.getPathList("ground_truth_point_files");
  if (p.given("ground_truth_transforms")) s.groundTruthTransforms = p.getPathList("ground_truth_transforms");
  s.outputDir = p.getPath("output_dir");
  s.evaluationPrimary = p.getString("evaluation");
  const int samples = p.getInt("specificity_samples");
  s.referenceSpecificitySamples = samples;
  s.evaluation.specificitySamples = samples;
  const auto seed = std::uint64_t(p.getInt("random_seed"));
  s.evaluation.seed = seed;
  s.groups.seed = seed;
  s.groups.permutations = p.getInt("permutations");
  s.groups.particlePermutations = p.getInt("particle_permutations");
  s.groups.parallelAnalysisPermutations = p.getInt("parallel_analysis_permutations");
  s.groups.parallelAnalysisPercentile = p.getDouble("parallel_analysis_percentile");
  s.modeSigmas = p.getDoubleList("mode_sigmas");
  s.modeFiles = p.getInt("mode_files");
  return s;
}

}  // namespace pssm
