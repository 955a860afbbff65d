#include "pssm/Analyze/AnalyzeParameters.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

using PT = ParamType;

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream ss(line);
  while (std::getline(ss, field, ',')) {
    const auto b = field.find_first_not_of(" \t\r");
    const auto e = field.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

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
                 "CSV with a header row and one row per shape in point_files order: optional `subject` column "
                 "(checked against the shapes), optional `group` column, other columns numeric covariates (e.g. age).")
      .input();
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
  t.add("permutations", PT::Int, "1000", "Label permutations of the global Hotelling T^2 test.").range(1, 10000000);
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
    const std::string e = p.getString("evaluation");
    if (e != "standard" && e != "reference")
      issues.push_back(p.issue("evaluation", "must be 'standard' or 'reference', got '" + e + "'"));
  });
  return t;
}

std::string stemOf(const std::string& path) { return std::filesystem::path(path).stem().string(); }

}  // namespace

const ParameterTable& analyzeParameterTable() {
  static const ParameterTable table = makeTable();
  return table;
}

CovariateTable readCovariateCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError("cannot read covariates file " + path);
  CovariateTable t;
  std::vector<std::string> header;
  int subjectCol = -1, groupCol = -1;
  std::vector<int> numericCols;
  std::vector<std::vector<double>> rows;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto fields = splitCsvLine(line);
    if (header.empty()) {
      header = fields;
      for (std::size_t c = 0; c < header.size(); ++c) {
        if (header[c].empty()) throw ParseError(path, lineNo, "", "empty column name in the header");
        if (header[c] == "subject")
          subjectCol = int(c);
        else if (header[c] == "group")
          groupCol = int(c);
        else {
          numericCols.push_back(int(c));
          t.names.push_back(header[c]);
        }
      }
      continue;
    }
    if (fields.size() != header.size())
      throw ParseError(path, lineNo, "", std::to_string(fields.size()) + " fields, the header has " +
                                             std::to_string(header.size()));
    if (subjectCol >= 0) t.subjects.push_back(fields[std::size_t(subjectCol)]);
    if (groupCol >= 0) {
      if (fields[std::size_t(groupCol)].empty()) throw ParseError(path, lineNo, "group", "empty group label");
      t.groups.push_back(fields[std::size_t(groupCol)]);
    }
    std::vector<double> values;
    for (int c : numericCols) {
      double v = 0;
      if (!parseDoubleStrict(fields[std::size_t(c)], v) || !std::isfinite(v))
        throw ParseError(path, lineNo, header[std::size_t(c)],
                         "'" + fields[std::size_t(c)] + "' is not a finite number (column " + header[std::size_t(c)] +
                             ")");
      values.push_back(v);
    }
    rows.push_back(std::move(values));
  }
  if (header.empty()) throw ParseError(path, 0, "", "empty covariates file (no header row)");
  t.values.resize(Eigen::Index(rows.size()), Eigen::Index(numericCols.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < numericCols.size(); ++c) t.values(Eigen::Index(r), Eigen::Index(c)) = rows[r][c];
  return t;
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
    CovariateTable t = readCovariateCsv(csv);
    if (std::size_t(t.values.rows()) != shapes)
      throw ParseError(csv, 0, "", std::to_string(t.values.rows()) + " data rows for " + std::to_string(shapes) +
                                       " shapes in point_files (one row per shape, in point_files order)");
    for (std::size_t i = 0; i < t.subjects.size(); ++i) {
      const std::string& listed = s.pointFiles[i * std::size_t(s.domainsPerShape)];
      const std::string& name = t.subjects[i];
      if (name != stemOf(listed) && name != std::filesystem::path(listed).filename().string() && name != listed)
        throw ParseError(csv, 0, "subject",
                         "row " + std::to_string(i + 1) + " names subject '" + name + "' but shape " +
                             std::to_string(i + 1) + " of point_files is " + listed);
    }
    if (!t.groups.empty()) {
      if (!s.groupLabels.empty())
        throw ParseError({p.issue("group_ids", "groups are given twice: in group_ids and in the group column of " + csv)});
      s.groupLabels = t.groups;
    }
    s.covariateNames = t.names;
    s.covariates = t.values;
  }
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
