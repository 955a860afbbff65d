// The tables pssm-analyze writes for people and their tools (CSV for R/Python, one JSON summary,
// particle files of the mean, the modes and the group means).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "pssm/Analyze/Analysis.h"
#include "pssm/Analyze/CorrespondenceError.h"
#include "pssm/Analyze/TimeTrend.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/IO/Parameters.h"

namespace fs = std::filesystem;

namespace pssm {
namespace {

double finite(double v) {
  if (!std::isfinite(v)) throw NumericalError("analysis output: a non-finite value would be written");
  return v;
}

std::string num(double v) { return formatDouble17(finite(v)); }

std::string safeName(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return o.empty() ? "_" : o;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

using Json = nlohmann::ordered_json;  // keys in the order written

// Numbers as JSON, refused when not finite (as num() does for the CSVs): JSON has no NaN or
// infinity, and analysis.json never stands in for a value with null.
Json array(const Vector& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(finite(v(i)));
  return a;
}

Json rows(const Matrix& m) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(array(m.row(i).transpose()));
  return a;
}

// Indented, UTF-8 kept as is; bytes that are not UTF-8 (a file name in another encoding) become U+FFFD.
std::string dumpJson(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace); }

std::string sigmaName(double sigma) { return (sigma > 0 ? "+" : "") + formatDouble(sigma) + "sd"; }

class Writer {
public:
  Writer(const AnalysisResults& r) : r_(r), dir_(r.outputDir.empty() ? fs::current_path() : fs::path(r.outputDir)) {
    fs::create_directories(dir_);
  }
  const std::vector<std::string>& files() const { return files_; }

  void text(const std::string& rel, const std::string& content) {
    const fs::path p = dir_ / rel;
    fs::create_directories(p.parent_path());
    writeFileAtomically(p.string(), [&](std::ostream& o) { o << content; });
    files_.push_back(rel);
  }

  // A shape vector as particle files: one per domain (suffix _domain<d> with several domains).
  void shape(const std::string& relBase, const Vector& v) {
    const PointMatrix all = r_.toPoints(v);
    Eigen::Index row = 0;
    for (std::size_t d = 0; d < r_.particlesPerDomain.size(); ++d) {
      const Eigen::Index m = r_.particlesPerDomain[d];
      const std::string rel =
          relBase + (r_.particlesPerDomain.size() > 1 ? "_domain" + std::to_string(d) : std::string()) + ".particles";
      const fs::path p = dir_ / rel;
      fs::create_directories(p.parent_path());
      writeParticles(p.string(), all.middleRows(row, m));
      files_.push_back(rel);
      row += m;
    }
  }

private:
  const AnalysisResults& r_;
  fs::path dir_;
  std::vector<std::string> files_;
};

std::string eigenvalueTable(const AnalysisResults& r) {
  std::ostringstream o;
  o << "mode,eigenvalue,explained_variance,cumulative_variance,parallel_analysis_threshold\n";
  for (Eigen::Index i = 0; i < r.eigenvalues.size(); ++i)
    o << i + 1 << ',' << num(r.eigenvalues(i)) << ',' << num(r.explainedVariance(i)) << ','
      << num(r.cumulativeVariance(i)) << ','
      << (i < r.parallelAnalysisThreshold.size() ? num(r.parallelAnalysisThreshold(i)) : std::string()) << '\n';
  return o.str();
}

std::string scoreTable(const AnalysisResults& r) {
  std::ostringstream o;
  o << "subject";
  if (!r.groupLabels.empty()) o << ",group";
  for (const auto& c : r.covariateNames) o << ',' << csvField(c);
  for (Eigen::Index k = 0; k < r.scores.cols(); ++k) o << ",mode_" << k + 1;
  o << '\n';
  for (Eigen::Index i = 0; i < r.scores.rows(); ++i) {
    o << csvField(r.subjectNames[std::size_t(i)]);
    if (!r.groupLabels.empty()) o << ',' << csvField(r.groupLabels[std::size_t(i)]);
    for (Eigen::Index c = 0; c < r.covariates.cols(); ++c) o << ',' << num(r.covariates(i, c));
    for (Eigen::Index k = 0; k < r.scores.cols(); ++k) o << ',' << num(r.scores(i, k));
    o << '\n';
  }
  return o.str();
}

std::string modeTable(const AnalysisResults& r) {
  static const char* axes = "xyz";
  std::ostringstream o;
  o << "particle,coordinate,mean";
  for (Eigen::Index k = 0; k < r.modes.cols(); ++k) o << ",mode_" << k + 1;
  o << '\n';
  for (Eigen::Index row = 0; row < r.modes.rows(); ++row) {
    o << row / r.dims << ',' << axes[row % r.dims] << ',' << num(r.mean(row));
    for (Eigen::Index k = 0; k < r.modes.cols(); ++k) o << ',' << num(r.modes(row, k));
    o << '\n';
  }
  return o.str();
}

std::string groupTestTable(const AnalysisResults& r) {
  std::ostringstream o;
  o << "group_a,group_b,n_a,n_b,modes_used,hotelling_t2,f_statistic,df1,df2,f_p_value,permutation_p_value,"
       "permutations,adjusted_p_value,correction\n";
  for (const auto& c : r.groupComparisons)
    o << csvField(c.groupA) << ',' << csvField(c.groupB) << ',' << c.countA << ',' << c.countB << ',' << c.modesUsed
      << ',' << num(c.hotellingT2) << ',' << num(c.fStatistic) << ',' << c.fDf1 << ',' << c.fDf2 << ','
      << num(c.fPValue) << ',' << num(c.permutationPValue) << ',' << c.permutations << ','
      << num(c.permutationPValueAdjusted) << ',' << r.pairCorrection << '\n';
  return o.str();
}

std::string particleTable(const AnalysisResults& r, const GroupComparison& c) {
  static const char* axes = "xyz";
  std::ostringstream o;
  o << "particle";
  for (int d = 0; d < r.dims; ++d) o << ",difference_" << axes[d];
  o << ",difference_magnitude";
  if (c.normalDisplacement.size() > 0) o << ",normal_displacement";
  o << ",t2,p_value,p_value_fdr";
  for (int d = 0; d < r.dims; ++d) o << ",lda_" << axes[d];
  o << '\n';
  for (Eigen::Index j = 0; j < r.particles; ++j) {
    o << j;
    for (int d = 0; d < r.dims; ++d) o << ',' << num(c.meanDifference(j, d));
    o << ',' << num(c.differenceMagnitude(j));
    if (c.normalDisplacement.size() > 0) o << ',' << num(c.normalDisplacement(j));
    o << ',' << num(c.particleT2(j)) << ',' << num(c.particlePValues(j)) << ',' << num(c.particlePValuesFdr(j));
    for (int d = 0; d < r.dims; ++d) o << ',' << num(c.ldaDisplacement(j, d));
    o << '\n';
  }
  return o.str();
}

std::string regressionTable(const AnalysisResults& r, const CovariateRegression& c) {
  static const char* axes = "xyz";
  std::ostringstream o;
  o << "particle";
  for (int d = 0; d < r.dims; ++d) o << ",slope_" << axes[d];
  for (int d = 0; d < r.dims; ++d) o << ",intercept_" << axes[d];
  o << '\n';
  for (Eigen::Index j = 0; j < r.particles; ++j) {
    o << j;
    for (int d = 0; d < r.dims; ++d) o << ',' << num(c.slope(r.dims * j + d));
    for (int d = 0; d < r.dims; ++d) o << ',' << num(c.intercept(r.dims * j + d));
    o << '\n';
  }
  return o.str();
}

std::string regressionTests(const AnalysisResults& r) {
  std::ostringstream o;
  o << "covariate,r_squared,f_statistic,permutation_p_value,permutations\n";
  for (const auto& c : r.regressions)
    o << csvField(c.covariate) << ',' << num(c.rSquared) << ',' << num(c.fStatistic) << ','
      << num(c.permutationPValue) << ',' << c.permutations << '\n';
  return o.str();
}

Json curvesJson(const EvaluationCurves& c) {
  return {{"modes", c.modes},
          {"compactness", array(c.compactness)},
          {"compactness_se", array(c.compactnessSe)},
          {"generalization", array(c.generalization)},
          {"generalization_se", array(c.generalizationSe)},
          {"specificity", array(c.specificity)},
          {"specificity_se", array(c.specificitySe)}};
}

std::string correspondenceErrorTable(const CorrespondenceErrorResult& c) {
  static const char* axes = "xyz";
  std::ostringstream o;
  o << "particle,error,spread,max_deviation,worst_shape";
  for (int d = 0; d < c.dims; ++d) o << ",reference_" << axes[d];
  o << '\n';
  for (Eigen::Index i = 0; i < c.error.size(); ++i) {
    o << i << ',' << num(c.error(i)) << ',' << num(c.spread(i)) << ',' << num(c.maxDeviation(i)) << ','
      << csvField(c.subjectNames[std::size_t(c.worstShape[std::size_t(i)])]);
    for (int d = 0; d < c.dims; ++d) o << ',' << num(c.meanPositions(i, d));
    o << '\n';
  }
  return o.str();
}

std::string correspondenceCoverageTable(const CorrespondenceErrorResult& c) {
  std::ostringstream o;
  o << "subject,shape_error,mean_spacing,uncovered_fraction,largest_gap,particle_file,ground_truth_file\n";
  for (int s = 0; s < c.shapes; ++s) {
    const auto file = [&](const std::vector<std::string>& v) {
      return std::size_t(s) < v.size() ? csvField(v[std::size_t(s)]) : std::string();
    };
    o << csvField(c.subjectNames[std::size_t(s)]) << ',' << num(c.shapeError(s)) << ',' << num(c.shapeSpacing(s))
      << ',' << num(c.uncoveredFraction(s)) << ',' << num(c.largestGap(s)) << ',' << file(c.particleFiles) << ','
      << file(c.groundTruthFiles) << '\n';
  }
  return o.str();
}

Json correspondenceErrorObject(const CorrespondenceErrorResult& c) {
  if (!c.available) return nullptr;
  return {{"shapes", c.shapes},
          {"particles", c.particles},
          {"ground_truth_points", c.groundTruthPoints},
          {"mean_spacing", finite(c.meanSpacing)},
          {"median", finite(c.median)},
          {"p90", finite(c.p90)},
          {"max", finite(c.max)},
          {"mean", finite(c.mean)},
          {"coverage_spacings", finite(c.coverageSpacings)},
          {"uncovered_fraction_mean", finite(c.uncoveredFraction.mean())},
          {"uncovered_fraction_max", finite(c.uncoveredFraction.maxCoeff())},
          {"largest_gap_max", finite(c.largestGap.maxCoeff())},
          {"subjects", c.subjectNames},
          {"shape_error", array(c.shapeError)},
          {"uncovered_fraction", array(c.uncoveredFraction)},
          {"largest_gap", array(c.largestGap)},
          {"particle_files", c.particleFiles},
          {"ground_truth_files", c.groundTruthFiles},
          {"transform_files", c.transformFiles}};
}

std::string summaryJson(const AnalysisResults& r) {
  Json groupTests = Json::array();
  for (const GroupComparison& c : r.groupComparisons)
    groupTests.push_back({{"group_a", c.groupA},
                          {"group_b", c.groupB},
                          {"n_a", c.countA},
                          {"n_b", c.countB},
                          {"modes_used", c.modesUsed},
                          {"hotelling_t2", finite(c.hotellingT2)},
                          {"f_statistic", finite(c.fStatistic)},
                          {"df1", c.fDf1},
                          {"df2", c.fDf2},
                          {"f_p_value", finite(c.fPValue)},
                          {"permutation_p_value", finite(c.permutationPValue)},
                          {"permutations", c.permutations},
                          {"adjusted_p_value", finite(c.permutationPValueAdjusted)}});
  Json regressions = Json::array();
  for (const CovariateRegression& c : r.regressions)
    regressions.push_back({{"covariate", c.covariate},
                           {"r_squared", finite(c.rSquared)},
                           {"f_statistic", finite(c.fStatistic)},
                           {"permutation_p_value", finite(c.permutationPValue)},
                           {"permutations", c.permutations}});
  const Json summary = {
      {"tool", "pssm-analyze"},
      {"shapes", r.shapes.cols()},
      {"dims", r.dims},
      {"particles", r.particles},
      {"domains_per_shape", r.domainsPerShape},
      {"particles_per_domain", r.particlesPerDomain},
      {"subjects", r.subjectNames},
      {"point_files", r.subjectFiles},
      {"group_labels", r.groupLabels},
      {"group_names", r.groupNames},
      {"covariate_names", r.covariateNames},
      {"covariates", rows(r.covariates)},
      {"pca",
       {{"eigenvalues", array(r.eigenvalues)},
        {"explained_variance", array(r.explainedVariance)},
        {"cumulative_variance", array(r.cumulativeVariance)},
        {"scores", rows(r.scores)}}},
      {"parallel_analysis",
       {{"retained_modes", r.parallelAnalysisModes}, {"threshold", array(r.parallelAnalysisThreshold)}}},
      {"evaluation",
       {{"primary", r.evaluationPrimary},
        {"reference", curvesJson(r.evaluationReference)},
        {"standard", curvesJson(r.evaluationStandard)}}},
      {"pair_correction", r.pairCorrection},
      {"group_tests", groupTests},
      {"regressions", regressions},
      {"correspondence_error", correspondenceErrorObject(r.correspondenceError)}};
  return dumpJson(summary) + "\n";
}

}  // namespace

std::string correspondenceErrorJson(const CorrespondenceErrorResult& c) {
  return dumpJson(correspondenceErrorObject(c));
}

std::vector<std::string> writeCorrespondenceErrorTables(const CorrespondenceErrorResult& c, const std::string& dir) {
  if (!c.available) return {};
  fs::create_directories(dir.empty() ? fs::current_path() : fs::path(dir));
  const std::vector<std::pair<std::string, std::string>> tables = {
      {"correspondence_error.csv", correspondenceErrorTable(c)},
      {"correspondence_coverage.csv", correspondenceCoverageTable(c)}};
  std::vector<std::string> names;
  for (const auto& [name, text] : tables) {
    writeFileAtomically(((dir.empty() ? fs::current_path() : fs::path(dir)) / name).string(),
                        [&](std::ostream& o) { o << text; });
    names.push_back(name);
  }
  return names;
}

std::vector<std::string> writeAnalysisTables(const AnalysisResults& r, const AnalysisSettings& s) {
  Writer w(r);
  w.text("pca_eigenvalues.csv", eigenvalueTable(r));
  w.text("pca_scores.csv", scoreTable(r));
  w.text("pca_modes.csv", modeTable(r));
  w.shape("mean_shape", r.mean);
  const Eigen::Index modeFiles = std::min<Eigen::Index>(s.modeFiles, r.eigenvalues.size());
  for (Eigen::Index m = 0; m < modeFiles; ++m)
    for (double sigma : r.modeSigmas)
      w.shape("modes/mode_" + std::to_string(m + 1) + "_" + sigmaName(sigma), r.modeShape(int(m), sigma));
  writeEvaluationCsv((fs::path(r.outputDir.empty() ? fs::current_path() : fs::path(r.outputDir)) /
                      "evaluation_reference.csv").string(), r.evaluationReference);
  writeEvaluationCsv((fs::path(r.outputDir.empty() ? fs::current_path() : fs::path(r.outputDir)) /
                      "evaluation_standard.csv").string(), r.evaluationStandard);
  std::vector<std::string> files = w.files();
  files.push_back("evaluation_reference.csv");
  files.push_back("evaluation_standard.csv");
  Writer g(r);
  if (!r.groupComparisons.empty()) {
    g.text("group_tests.csv", groupTestTable(r));
    for (const auto& c : r.groupComparisons)
      g.text("group_" + safeName(c.groupA) + "_vs_" + safeName(c.groupB) + "_particles.csv", particleTable(r, c));
    for (const auto& name : r.groupNames) {
      Vector sum = Vector::Zero(r.shapes.rows());
      int n = 0;
      for (std::size_t i = 0; i < r.groupLabels.size(); ++i)
        if (r.groupLabels[i] == name) {
          sum += r.shapes.col(Eigen::Index(i));
          ++n;
        }
      g.shape("group_mean_" + safeName(name), sum / double(n));
    }
  }
  if (!r.regressions.empty()) {
    g.text("regression_tests.csv", regressionTests(r));
    for (const auto& c : r.regressions) {
      g.text("regression_" + safeName(c.covariate) + ".csv", regressionTable(r, c));
      g.shape("regression_" + safeName(c.covariate) + "_intercept", c.intercept);
    }
  }
  const auto trend = writeTimeTrendFiles(r);
  files.insert(files.end(), trend.begin(), trend.end());
  const auto ce = writeCorrespondenceErrorTables(r.correspondenceError, r.outputDir);
  files.insert(files.end(), ce.begin(), ce.end());
  g.text("analysis.json", summaryJson(r));
  files.insert(files.end(), g.files().begin(), g.files().end());
  return files;
}

}  // namespace pssm
