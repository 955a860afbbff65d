// analysis.json and the correspondence-error JSON (Libs/Analyze/src/AnalysisTables.cxx), written
// through nlohmann::json and read back with it: every key, numbers bit for bit, strings that need
// escaping intact, the same bytes for the same results, non-finite numbers refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "TempDir.h"
#include "ReportTestData.h"
#include "pssm/Analyze/Analysis.h"
#include "pssm/Analyze/CorrespondenceError.h"
#include "pssm/Common/Exceptions.h"

using namespace pssm;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

std::string slurp(const fs::path& p) { return test::readAll(p.string()); }

// Quote, backslash, tab, a control character, a newline and non-ASCII UTF-8 (é, 形).
const std::string kAwkward = "sub\"ject\\01\t\x01\n_\xC3\xA9_\xE5\xBD\xA2";

void expectVector(const Json& j, const Vector& v, const std::string& what) {
  ASSERT_TRUE(j.is_array()) << what;
  ASSERT_EQ(j.size(), std::size_t(v.size())) << what;
  for (Eigen::Index i = 0; i < v.size(); ++i) EXPECT_EQ(j[std::size_t(i)].get<double>(), v(i)) << what << "[" << i << "]";
}

void expectRows(const Json& j, const Matrix& m, const std::string& what) {
  ASSERT_EQ(j.size(), std::size_t(m.rows())) << what;
  for (Eigen::Index i = 0; i < m.rows(); ++i) expectVector(j[std::size_t(i)], m.row(i).transpose(), what);
}

CorrespondenceErrorResult sampleCorrespondence() {
  CorrespondenceErrorResult c;
  c.available = true;
  c.shapes = 2;
  c.particles = 3;
  c.groundTruthPoints = 12;
  c.dims = 3;
  c.subjectNames = {kAwkward, "b"};
  c.particleFiles = {"/data/" + kAwkward + ".particles", "/data/b.particles"};
  c.groundTruthFiles = {"/gt/a.particles", "/gt/b.particles"};
  c.meanSpacing = 0.1 + 0.2;
  c.median = 1.0 / 3.0;
  c.p90 = 2.5e-17;
  c.max = 1e300;
  c.mean = 0.5;
  c.shapeError = Vector::Constant(2, 0.7);
  c.shapeSpacing = Vector::Constant(2, 1.0);
  c.uncoveredFraction = (Vector(2) << 0.0, 0.125).finished();
  c.largestGap = (Vector(2) << 1.5, 2.75).finished();
  return c;
}

}  // namespace

TEST(AnalysisJson, EveryKeyAndValueReadsBack) {
  AnalysisResults r = reporttest::syntheticEllipsoidResults(6, 24, true);
  const test::TempDir tmp;
  r.outputDir = tmp.path();
  r.subjectNames[0] = kAwkward;
  r.subjectFiles[0] = "/cohort/" + kAwkward + "_world.particles";
  r.covariateNames = {"age"};
  r.covariates = Matrix::Zero(6, 1);
  for (int i = 0; i < 6; ++i) r.covariates(i, 0) = 40.5 + i / 3.0;
  AnalysisSettings s;
  s.modeFiles = 1;
  const auto files = writeAnalysisTables(r, s);
  EXPECT_NE(std::find(files.begin(), files.end(), "analysis.json"), files.end());

  const auto j = nlohmann::ordered_json::parse(slurp(fs::path(r.outputDir) / "analysis.json"));
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"tool", "shapes", "dims", "particles", "domains_per_shape",
                                            "particles_per_domain", "subjects", "point_files", "group_labels",
                                            "group_names", "covariate_names", "covariates", "pca", "parallel_analysis",
                                            "evaluation", "pair_correction", "group_tests", "regressions",
                                            "correspondence_error"}));
  EXPECT_EQ(j.at("tool"), "pssm-analyze");
  EXPECT_EQ(j.at("shapes"), 6);
  EXPECT_EQ(j.at("dims"), 3);
  EXPECT_EQ(j.at("particles"), 24);
  EXPECT_EQ(j.at("particles_per_domain").get<std::vector<int>>(), std::vector<int>{24});
  EXPECT_EQ(j.at("subjects").get<std::vector<std::string>>(), r.subjectNames);
  EXPECT_EQ(j.at("subjects")[0].get<std::string>(), kAwkward);
  EXPECT_EQ(j.at("point_files").get<std::vector<std::string>>(), r.subjectFiles);
  EXPECT_EQ(j.at("group_labels").get<std::vector<std::string>>(), r.groupLabels);
  EXPECT_EQ(j.at("group_names").get<std::vector<std::string>>(), r.groupNames);
  EXPECT_EQ(j.at("covariate_names").get<std::vector<std::string>>(), r.covariateNames);
  expectRows(j.at("covariates"), r.covariates, "covariates");
  const auto& pca = j.at("pca");
  expectVector(pca.at("eigenvalues"), r.eigenvalues, "eigenvalues");
  expectVector(pca.at("explained_variance"), r.explainedVariance, "explained_variance");
  expectVector(pca.at("cumulative_variance"), r.cumulativeVariance, "cumulative_variance");
  expectRows(pca.at("scores"), r.scores, "scores");
  EXPECT_EQ(j.at("parallel_analysis").at("retained_modes"), r.parallelAnalysisModes);
  expectVector(j.at("parallel_analysis").at("threshold"), r.parallelAnalysisThreshold, "threshold");
  EXPECT_EQ(j.at("evaluation").at("primary"), "standard");
  const auto& standard = j.at("evaluation").at("standard");
  EXPECT_EQ(standard.at("modes").get<std::vector<int>>(), r.evaluationStandard.modes);
  expectVector(standard.at("generalization"), r.evaluationStandard.generalization, "generalization");
  expectVector(j.at("evaluation").at("reference").at("specificity_se"), r.evaluationReference.specificitySe,
               "specificity_se");
  EXPECT_EQ(j.at("pair_correction"), "none");
  ASSERT_EQ(j.at("group_tests").size(), 1u);
  const auto& g = j.at("group_tests")[0];
  EXPECT_EQ(g.at("group_a"), "control");
  EXPECT_EQ(g.at("group_b"), "patient");
  EXPECT_EQ(g.at("n_a"), 3);
  EXPECT_EQ(g.at("df2"), 3);
  EXPECT_EQ(g.at("hotelling_t2").get<double>(), 14.2);
  EXPECT_EQ(g.at("permutations"), 999);
  EXPECT_EQ(g.at("adjusted_p_value").get<double>(), 0.021);
  EXPECT_TRUE(j.at("regressions").empty());
  EXPECT_TRUE(j.at("correspondence_error").is_null());

  // The same results give the same bytes.
  const std::string first = slurp(fs::path(r.outputDir) / "analysis.json");
  writeAnalysisTables(r, s);
  EXPECT_EQ(slurp(fs::path(r.outputDir) / "analysis.json"), first);
  EXPECT_NE(first.find(R"("sub\"ject\\01\t\u0001\n_)" "\xC3\xA9_\xE5\xBD\xA2\""), std::string::npos) << first;
}

TEST(AnalysisJson, CorrespondenceErrorObjectReadsBack) {
  const CorrespondenceErrorResult c = sampleCorrespondence();
  const auto j = Json::parse(correspondenceErrorJson(c));
  EXPECT_EQ(j.at("shapes"), 2);
  EXPECT_EQ(j.at("particles"), 3);
  EXPECT_EQ(j.at("ground_truth_points"), 12);
  EXPECT_EQ(j.at("mean_spacing").get<double>(), 0.1 + 0.2);
  EXPECT_EQ(j.at("median").get<double>(), 1.0 / 3.0);
  EXPECT_EQ(j.at("p90").get<double>(), 2.5e-17);
  EXPECT_EQ(j.at("max").get<double>(), 1e300);
  EXPECT_EQ(j.at("uncovered_fraction_mean").get<double>(), 0.0625);
  EXPECT_EQ(j.at("uncovered_fraction_max").get<double>(), 0.125);
  EXPECT_EQ(j.at("largest_gap_max").get<double>(), 2.75);
  EXPECT_EQ(j.at("coverage_spacings").get<double>(), 2.0);
  EXPECT_EQ(j.at("subjects")[0].get<std::string>(), kAwkward);
  EXPECT_EQ(j.at("particle_files")[0].get<std::string>(), "/data/" + kAwkward + ".particles");
  expectVector(j.at("largest_gap"), c.largestGap, "largest_gap");
  EXPECT_TRUE(j.at("transform_files").is_array() && j.at("transform_files").empty());
  EXPECT_EQ(correspondenceErrorJson(c), correspondenceErrorJson(c));

  CorrespondenceErrorResult none;
  EXPECT_TRUE(Json::parse(correspondenceErrorJson(none)).is_null());
}

TEST(AnalysisJson, NonFiniteNumbersAreRefused) {
  CorrespondenceErrorResult c = sampleCorrespondence();
  c.largestGap(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(correspondenceErrorJson(c), NumericalError);
  c = sampleCorrespondence();
  c.median = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(correspondenceErrorJson(c), NumericalError);

  AnalysisResults r = reporttest::syntheticEllipsoidResults(6, 24, true);
  const test::TempDir tmp;
  r.outputDir = tmp.path();
  r.groupComparisons[0].hotellingT2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(writeAnalysisTables(r, AnalysisSettings{}), NumericalError);
  EXPECT_FALSE(fs::exists(fs::path(r.outputDir) / "analysis.json"));
}
