// pssm-optimize runs with the time models (issue 11): spheres whose radius grows linearly with the
// explanatory variable, so the fitted slope of every particle is known (radial, length b in world
// units); the mixed-effects files; resume; bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <tuple>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "OptimizeTestSupport.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/OptimizeRun.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {

constexpr double kA = 6.0, kB = 0.8;  // radius a + b t (world units)

/// n spheres centred at the origin, radius a + b t_i with t_i = i, on `size` voxels of `spacing`.
std::vector<std::string> makeGrowingSpheres(const std::string& dir, int n, int size, double spacing) {
  std::vector<std::string> files;
  for (int i = 0; i < n; ++i) {
    const double r = kA + kB * i;
    files.push_back(dir + "/sph" + std::to_string(i) + ".nrrd");
    writeAnalyticDT<3>(files.back(), size, spacing, [&](const PointD<3>& x) { return x.norm() - r; });
  }
  return files;
}

std::string xmlFor(const std::vector<std::string>& inputs, const std::string& extra) {
  std::string s = "<?xml version=\"1.0\" ?>\n<inputs>\n";
  for (const auto& f : inputs) s += fs::path(f).filename().string() + "\n";
  s += "</inputs>\n<explanatory_variable>";
  for (std::size_t i = 0; i < inputs.size(); ++i) s += std::to_string(i) + " ";
  return s + "</explanatory_variable>\n<output_dir>out</output_dir>\n" + extra;
}

const std::string kRun =
    "<number_of_particles>32</number_of_particles>\n<iterations_per_split>8</iterations_per_split>\n"
    "<optimization_iterations>16</optimization_iterations>\n<starting_regularization>10</starting_regularization>\n"
    "<ending_regularization>0.1</ending_regularization>\n<procrustes_interval>2</procrustes_interval>\n"
    "<procrustes_scaling>0</procrustes_scaling>\n<checkpointing_interval>5</checkpointing_interval>\n"
    "<save_init_splits>0</save_init_splits>\n";

struct SlopeStats {
  double meanLength = 0, worstLength = 0, minCosine = 1;
};

/// |slope| per particle against b, and the cosine of slope with the radial direction of the mean
/// world position (the spheres are concentric, so the true slope is b times that direction).
SlopeStats slopeStats(const std::string& out, int shapes) {
  const PointMatrix slope = readParticles(out + "/slope");
  PointMatrix mean = PointMatrix::Zero(slope.rows(), 3);
  for (int i = 0; i < shapes; ++i) mean += readParticles(out + "/sph" + std::to_string(i) + "_world.particles");
  mean /= shapes;
  const Vector3 centre = mean.colwise().mean().transpose();
  SlopeStats s;
  for (Eigen::Index p = 0; p < slope.rows(); ++p) {
    const Vector3 g = slope.row(p).transpose();
    const Vector3 radial = (mean.row(p).transpose() - centre).normalized();
    s.meanLength += g.norm() / double(slope.rows());
    s.worstLength = std::max(s.worstLength, std::abs(g.norm() - kB));
    s.minCosine = std::min(s.minCosine, g.dot(radial) / g.norm());
  }
  return s;
}

}  // namespace

// The known answer: |slope| = b = 0.8 world units per unit t, radial, for every particle; the
// same in world units when the images have another spacing (the term works in 1/spacing units).
TEST(TimeModelRun, RegressionSlopeOfGrowingSpheresIsTheGrowthRate) {
  for (const auto& [size, spacing] : {std::pair{32, 1.0}, std::pair{40, 0.8}}) {
    const std::string dir = freshDirectory("tm-regression-" + std::to_string(size));
    const auto inputs = makeGrowingSpheres(dir, 6, size, spacing);
    const RunSummary sum = runXml(dir, xmlFor(inputs, kRun));
    ASSERT_FALSE(sum.phases.empty());
    EXPECT_EQ(sum.phases.back().name, "optimize_regression");
    const SlopeStats st = slopeStats(dir + "/out", 6);
    std::cout << "spacing " << spacing << ": mean |slope| " << st.meanLength << " (b = " << kB << "), worst |(|slope| - b)| "
              << st.worstLength << ", min cos(slope, radial) " << st.minCosine << "\n";
    EXPECT_NEAR(st.meanLength, kB, 0.02 * kB) << spacing;  // measured 0.07%
    EXPECT_LT(st.worstLength, 0.05 * kB) << spacing;  // measured 0.010 (1.2%)
    EXPECT_GT(st.minCosine, 0.99) << spacing;  // measured 0.997
    const PointMatrix intercept = readParticles(dir + "/out/intercept");
    ASSERT_EQ(intercept.rows(), 32);
    const auto j = nlohmann::json::parse(readFileBytes(dir + "/out/regression.json"));
    EXPECT_EQ(j.at("model"), "regression");
    EXPECT_EQ(j.at("shape_space_unit").get<double>(), spacing);
    EXPECT_EQ(j.at("explanatory_variable").size(), 6u);
    EXPECT_EQ(j.at("shapes").at(5), "sph5");
    ASSERT_EQ(j.at("slope").size(), 32u);
    // the JSON holds the same numbers as the text file (which rounds them)
    EXPECT_NEAR(j["slope"][7][2].get<double>(), readParticles(dir + "/out/slope")(7, 2), 1e-9);
    // a radius that is exactly linear in t: the regression explains nearly all the variance
    EXPECT_GT(j.at("r_squared").get<double>(), 0.95);
    EXPECT_FALSE(fs::exists(dir + "/out/sloperand"));
  }
}

// A mean-model stage inside the optimization (mean_model_iterations), then the regression: two
// phases on one alpha schedule that ends at ending_regularization; resume across the switch.
TEST(TimeModelRun, MeanModelStageThenRegressionResumesToTheSameFiles) {
  const std::string dir = freshDirectory("tm-resume");
  const auto inputs = makeGrowingSpheres(dir, 5, 32, 1.0);
  const std::string xml = xmlFor(inputs, kRun + "<mean_model_iterations>6</mean_model_iterations>\n");
  const RunSummary sum = runXml(dir, xml);
  ASSERT_GE(sum.phases.size(), 2u);
  EXPECT_EQ(sum.phases[sum.phases.size() - 2].name, "optimize");
  EXPECT_EQ(sum.phases[sum.phases.size() - 2].iterations, 6);
  EXPECT_EQ(sum.phases.back().name, "optimize_regression");
  EXPECT_EQ(sum.phases.back().iterations, 10);
  EXPECT_EQ(sum.finalAlpha, 0.1);
  const std::string log = readFileBytes(dir + "/out/energy.csv");
  EXPECT_NE(log.find("\noptimize,5,"), std::string::npos);
  EXPECT_NE(log.find("\noptimize_regression,9,"), std::string::npos);
  std::vector<std::string> names = {"slope", "intercept", "regression.json", "energy.csv", "sph3_world.particles"};
  std::vector<std::string> ref;
  for (const auto& n : names) ref.push_back(readFileBytes(dir + "/out/" + n));
  // the split rounds take 5 x 8 = 40 iterations (1->2->...->32): stop inside the mean stage,
  // at the switch and inside the regression phase
  for (long stopAt : {43L, 46L, 50L}) {
    EXPECT_TRUE(runInterrupted(dir, xml, stopAt));
    EXPECT_FALSE(fs::exists(dir + "/out/slope"));
    resumeRun(dir, xml);
    for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(ref[i], readFileBytes(dir + "/out/" + names[i])) << names[i] << " " << stopAt;
  }
}

// timepts_per_subject 2: mixed effects over 4 subjects x 2 visits; the reference's four files
// and mixed_effects.json with one random effect per subject and particle.
TEST(TimeModelRun, MixedEffectsWritesItsFiles) {
  const std::string dir = freshDirectory("tm-mixed");
  const auto inputs = makeGrowingSpheres(dir, 8, 32, 1.0);
  const RunSummary sum = runXml(dir, xmlFor(inputs, kRun + "<timepts_per_subject>2</timepts_per_subject>\n"));
  EXPECT_EQ(sum.phases.back().name, "optimize_mixed_effects");
  EXPECT_EQ(readParticles(dir + "/out/slope").rows(), 32);
  EXPECT_EQ(readParticles(dir + "/out/intercept").rows(), 32);
  const PointMatrix sr = readParticles(dir + "/out/sloperand", 12);  // 4 subjects x 3 coordinates a line
  const PointMatrix ir = readParticles(dir + "/out/interceptrand", 12);
  EXPECT_EQ(sr.rows(), 32);
  EXPECT_EQ(ir.rows(), 32);
  const auto j = nlohmann::json::parse(readFileBytes(dir + "/out/mixed_effects.json"));
  EXPECT_EQ(j.at("model"), "mixed_effects");
  EXPECT_EQ(j.at("subjects"), nlohmann::json::array({"0", "1", "2", "3"}));
  EXPECT_EQ(j.at("subject_of_shape").at(3), "1");
  ASSERT_EQ(j.at("random_effects").size(), 4u);
  EXPECT_NEAR(j["random_effects"]["2"]["slope"][5][1].get<double>(), sr(5, 2 * 3 + 1), 1e-9);
  ASSERT_EQ(j.at("sigma2").size(), 32u);
  ASSERT_EQ(j.at("D").at(0).size(), 3u);
  EXPECT_GE(j["D"][0][0][0].get<double>(), 0.0);
  EXPECT_GE(j.at("v_epsilon").get<double>(), 0.0);
  // the same growth for every subject: the fixed slope is the growth rate, as in the regression
  double mean = 0;
  const PointMatrix slope = readParticles(dir + "/out/slope");
  for (Eigen::Index p = 0; p < slope.rows(); ++p) mean += slope.row(p).norm() / double(slope.rows());
  std::cout << "mixed effects: mean |fixed slope| " << mean << " (b = " << kB << ")\n";
  EXPECT_NEAR(mean, kB, 0.02 * kB);  // measured 0.8008
}

// The warm-started EM's state is checkpointed: a run stopped inside the mixed-effects phase and
// resumed ends in the same files as the uninterrupted run (checked to fail when restore drops the state).
TEST(TimeModelRun, MixedEffectsWarmStartResumesToTheSameFiles) {
  const std::string dir = freshDirectory("tm-mixed-resume");
  const auto inputs = makeGrowingSpheres(dir, 8, 32, 1.0);
  const std::string xml = xmlFor(inputs, kRun + "<timepts_per_subject>2</timepts_per_subject>\n");
  runXml(dir, xml);
  std::vector<std::string> names = {"slope", "sloperand", "mixed_effects.json", "energy.csv", "sph5_world.particles"};
  std::vector<std::string> ref;
  for (const auto& n : names) ref.push_back(readFileBytes(dir + "/out/" + n));
  const auto j = nlohmann::json::parse(ref[2]);
  EXPECT_EQ(j.at("em_iterations").at(0).at(0).get<int>(), 5);  // the final fit is a warm refit
  for (long stopAt : {44L, 50L}) {  // the split rounds take 40 iterations: inside the phase
    EXPECT_TRUE(runInterrupted(dir, xml, stopAt));
    resumeRun(dir, xml);
    for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(ref[i], readFileBytes(dir + "/out/" + names[i])) << names[i] << " " << stopAt;
  }
}

/// Mean |row| of a slope file with `dim` columns, over rows [first, first + count).
double meanSlopeLength(const std::string& path, int dim, int first, int count) {
  const PointMatrix slope = readParticles(path, dim);
  double mean = 0;
  for (int p = first; p < first + count; ++p) mean += slope.row(p).norm() / double(count);
  return mean;
}

// The regression phase in 2D (circles) and with two domains per shape (two concentric spheres
// growing at different rates): every particle's slope is its domain's growth rate.
TEST(TimeModelRun, RegressionIn2DAndWithTwoDomainsPerShape) {
  const std::string run =
      "<iterations_per_split>8</iterations_per_split>\n<optimization_iterations>16</optimization_iterations>\n"
      "<starting_regularization>10</starting_regularization>\n<ending_regularization>0.1</ending_regularization>\n"
      "<procrustes_interval>2</procrustes_interval>\n<procrustes_scaling>0</procrustes_scaling>\n"
      "<checkpointing_interval>0</checkpointing_interval>\n<save_init_splits>0</save_init_splits>\n";
  {
    const std::string dir = freshDirectory("tm-2d");
    std::vector<std::string> inputs;
    for (int i = 0; i < 6; ++i) {
      inputs.push_back(dir + "/c" + std::to_string(i) + ".nrrd");
      const double r = kA + kB * i;
      writeAnalyticDT<2>(inputs.back(), 32, 1.0, [&](const PointD<2>& x) { return x.norm() - r; });
    }
    const RunSummary sum = runXml(dir, xmlFor(inputs, run + "<number_of_particles>24</number_of_particles>\n"));
    EXPECT_EQ(sum.dimension, 2);
    EXPECT_EQ(sum.phases.back().name, "optimize_regression");
    const double mean = meanSlopeLength(dir + "/out/slope", 2, 0, 24);
    std::cout << "2D: mean |slope| " << mean << " (b = " << kB << ")\n";
    EXPECT_NEAR(mean, kB, 0.03 * kB);
  }
  {
    const std::string dir = freshDirectory("tm-two-domains");
    std::vector<std::string> inputs;
    std::string t;
    for (int i = 0; i < 6; ++i) {
      for (const auto& [name, a, b] : {std::tuple{"outer", kA + 3, kB}, std::tuple{"inner", 3.0, 0.3}}) {
        inputs.push_back(dir + "/" + name + std::to_string(i) + ".nrrd");
        const double r = a + b * i;
        writeAnalyticDT<3>(inputs.back(), 36, 1.0, [&](const PointD<3>& x) { return x.norm() - r; });
      }
      t += std::to_string(i) + " ";
    }
    std::string xml = "<?xml version=\"1.0\" ?>\n<inputs>\n";
    for (const auto& f : inputs) xml += fs::path(f).filename().string() + "\n";
    xml += "</inputs>\n<domains_per_shape>2</domains_per_shape>\n<number_of_particles>16 16</number_of_particles>\n"
           "<explanatory_variable>" + t + "</explanatory_variable>\n<output_dir>out</output_dir>\n" + run;
    const RunSummary sum = runXml(dir, xml);
    EXPECT_EQ(sum.phases.back().name, "optimize_regression");
    const double outer = meanSlopeLength(dir + "/out/slope", 3, 0, 16), inner = meanSlopeLength(dir + "/out/slope", 3, 16, 16);
    std::cout << "two domains: mean |slope| " << outer << " (b = " << kB << "), " << inner << " (b = 0.3)\n";
    EXPECT_NEAR(outer, kB, 0.03 * kB);
    EXPECT_NEAR(inner, 0.3, 0.03 * 0.3);
  }
}

TEST(TimeModelRun, ExplanatoryCountMismatchExitsWith2NamingTheTag) {
  const std::string dir = freshDirectory("tm-bad");
  const auto inputs = makeGrowingSpheres(dir, 3, 32, 1.0);
  std::string xml = xmlFor(inputs, kRun);
  xml.replace(xml.find("<explanatory_variable>"), std::string("<explanatory_variable>0 1 2 ").size(),
              "<explanatory_variable>0 1 ");
  std::ofstream(dir + "/p.xml") << xml;
  const std::string cmd = std::string(PSSM_TOOL_DIR) + "/pssm-optimize --quiet " + dir + "/p.xml 2> " + dir + "/err.txt";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = readFileBytes(dir + "/err.txt");
  EXPECT_NE(err.find("<explanatory_variable> has 2 values but there are 3 shapes"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/out/slope"));
  // a mean-model stage that leaves the time model nothing: exit 2 naming the tag
  std::ofstream(dir + "/q.xml") << xmlFor(inputs, kRun + "<mean_model_iterations>16</mean_model_iterations>\n");
  const std::string cmd2 = std::string(PSSM_TOOL_DIR) + "/pssm-optimize --quiet " + dir + "/q.xml 2> " + dir + "/err2.txt";
  const int rc2 = std::system(cmd2.c_str());
  ASSERT_TRUE(WIFEXITED(rc2));
  EXPECT_EQ(WEXITSTATUS(rc2), 2);
  EXPECT_NE(readFileBytes(dir + "/err2.txt").find("<mean_model_iterations> 16 leaves no optimization iteration"),
            std::string::npos)
      << readFileBytes(dir + "/err2.txt");
}

namespace {

/// The XML of xmlFor with the explanatory variable from a covariates file instead.
std::string covariatesXml(const std::vector<std::string>& inputs, const std::string& csv, const std::string& extra) {
  std::string s = "<?xml version=\"1.0\" ?>\n<inputs>\n";
  for (const auto& f : inputs) s += fs::path(f).filename().string() + "\n";
  return s + "</inputs>\n<covariates_file>" + csv + "</covariates_file>\n<explanatory_column>age</explanatory_column>\n"
             "<output_dir>out</output_dir>\n" + extra;
}

std::vector<std::string> runOutputs(const std::string& out, int shapes) {
  std::vector<std::string> bytes;
  for (int i = 0; i < shapes; ++i)
    for (const char* kind : {"_world.particles", "_local.particles"})
      bytes.push_back(readFileBytes(out + "/sph" + std::to_string(i) + kind));
  for (const char* f : {"slope", "intercept", "transform"}) bytes.push_back(readFileBytes(out + "/" + f));
  return bytes;
}

struct ToolResult {
  int code = -1;
  std::string err;
};

ToolResult runOptimizeTool(const std::string& dir, const std::string& xml) {
  std::ofstream(dir + "/p.xml") << xml;
  const std::string cmd = std::string(PSSM_TOOL_DIR) + "/pssm-optimize --quiet " + dir + "/p.xml 2> " + dir + "/err.txt";
  const int rc = std::system(cmd.c_str());
  ToolResult r;
  if (WIFEXITED(rc)) r.code = WEXITSTATUS(rc);
  r.err = readFileBytes(dir + "/err.txt");
  return r;
}

}  // namespace

// <covariates_file> + <explanatory_column> is the same run as <explanatory_variable> (regression)
// and as <explanatory_variable> + <timepts_per_subject> (a subject column with ids repeated in
// individual-major blocks): byte-identical particles, transforms, slope and intercept.
TEST(TimeModelRun, CovariatesFileGivesTheSameRunAsExplanatoryVariable) {
  const std::string dir = freshDirectory("tm-covariates");
  const auto inputs = makeGrowingSpheres(dir, 6, 32, 1.0);
  {
    std::string csv = "# the explanatory variable of each sphere\nshape,subject,age,weight\n";
    for (int i = 0; i < 6; ++i) csv += "sph" + std::to_string(i) + ",p" + std::to_string(i) + "," + std::to_string(i) + ",70\n";
    std::ofstream(dir + "/cov.csv") << csv;
    const RunSummary a = runXml(dir, xmlFor(inputs, kRun));
    EXPECT_EQ(a.phases.back().name, "optimize_regression");
    const auto ref = runOutputs(dir + "/out", 6);
    fs::remove_all(dir + "/out");
    const RunSummary b = runXml(dir, covariatesXml(inputs, "cov.csv", kRun));
    EXPECT_EQ(b.phases.back().name, "optimize_regression");  // every subject id once: regression
    const auto got = runOutputs(dir + "/out", 6);
    ASSERT_EQ(ref.size(), got.size());
    for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_TRUE(ref[i] == got[i]) << "regression output " << i;
  }
  {
    fs::remove_all(dir + "/out");
    std::string csv = "subject,age\n";
    for (int i = 0; i < 6; ++i) csv += "id" + std::to_string(i / 2) + "," + std::to_string(i) + "\n";
    std::ofstream(dir + "/visits.csv") << csv;
    const RunSummary a = runXml(dir, xmlFor(inputs, kRun + "<timepts_per_subject>2</timepts_per_subject>\n"));
    EXPECT_EQ(a.phases.back().name, "optimize_mixed_effects");
    auto ref = runOutputs(dir + "/out", 6);
    ref.push_back(readFileBytes(dir + "/out/sloperand"));
    fs::remove_all(dir + "/out");
    const RunSummary b = runXml(dir, covariatesXml(inputs, "visits.csv", kRun));
    EXPECT_EQ(b.phases.back().name, "optimize_mixed_effects");
    auto got = runOutputs(dir + "/out", 6);
    got.push_back(readFileBytes(dir + "/out/sloperand"));
    for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_TRUE(ref[i] == got[i]) << "mixed-effects output " << i;
    const auto j = nlohmann::json::parse(readFileBytes(dir + "/out/mixed_effects.json"));
    EXPECT_EQ(j.at("subjects"), nlohmann::json::array({"id0", "id1", "id2"}));
  }
}

// Unequal visits (2, 3 and 4 per individual, interleaved): mixed effects, one random effect
// per individual, in order of first appearance.
TEST(TimeModelRun, CovariatesFileWithUnequalVisitsRunsMixedEffects) {
  const std::string dir = freshDirectory("tm-covariates-unequal");
  const auto inputs = makeGrowingSpheres(dir, 9, 32, 1.0);
  const std::vector<std::string> ids = {"ann", "bob", "cy", "bob", "cy", "ann", "cy", "bob", "cy"};
  std::string csv = "subject,group,age\n";
  for (int i = 0; i < 9; ++i) csv += ids[std::size_t(i)] + ",g," + std::to_string(i) + "\n";
  std::ofstream(dir + "/cov.csv") << csv;
  const RunSummary sum = runXml(dir, covariatesXml(inputs, "cov.csv", kRun));
  EXPECT_EQ(sum.phases.back().name, "optimize_mixed_effects");
  const auto j = nlohmann::json::parse(readFileBytes(dir + "/out/mixed_effects.json"));
  EXPECT_EQ(j.at("subjects"), nlohmann::json::array({"ann", "bob", "cy"}));
  EXPECT_EQ(j.at("subject_of_shape").at(7), "bob");
  EXPECT_EQ(j.at("random_effects").size(), 3u);
  EXPECT_EQ(readParticles(dir + "/out/sloperand", 9).rows(), 32);
  double mean = 0;
  const PointMatrix slope = readParticles(dir + "/out/slope");
  for (Eigen::Index p = 0; p < slope.rows(); ++p) mean += slope.row(p).norm() / double(slope.rows());
  std::cout << "unequal visits: mean |fixed slope| " << mean << " (b = " << kB << ")\n";
  EXPECT_NEAR(mean, kB, 0.05 * kB);
}

// Bad covariates input: exit 2 before any work, naming the file and line (or the tag), nothing written.
TEST(TimeModelRun, CovariatesFileBadInputExitsWith2NamingFileAndLine) {
  const std::string dir = freshDirectory("tm-covariates-bad");
  const auto inputs = makeGrowingSpheres(dir, 3, 32, 1.0);
  auto expectError = [&](const std::string& csv, const std::string& xml, const std::string& needle) {
    std::ofstream(dir + "/c.csv") << csv;
    const ToolResult r = runOptimizeTool(dir, xml);
    EXPECT_EQ(r.code, 2) << needle << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out"));
  };
  const std::string xml = covariatesXml(inputs, "c.csv", kRun);
  const std::string csvPath = dir + "/c.csv";
  expectError("age\n0\n1\n", xml, csvPath + ":3: 2 data rows for 3 shapes");
  expectError("age\n1\n1\n1\n", xml, csvPath + ":1: column 'age' is constant (all 3 values are 1)");
  expectError("age\n0\nnan\n2\n", xml, csvPath + ":3: 'nan' is not a finite number (column age)");
  expectError("years,weight\n0,1\n1,2\n2,3\n", xml, csvPath + ":1: no numeric column 'age' (numeric columns: years, weight)");
  expectError("subject,group,age\na,x,0\na,y,1\nb,x,2\n", xml,
              csvPath + ":3: subject 'a' is in group 'y' here but in group 'x' on line 2 (contradicting rows)");
  expectError("shape,age\nsph0,0\nsph0,1\nsph2,2\n", xml, csvPath + ":3: shape 'sph0' is listed twice (also on line 2)");
  expectError("shape,age\nsph0,0\nsph2,1\nsph1,2\n", xml, csvPath + ":3: row 2 names shape 'sph2' but shape 2 is");
  std::string noFile = xmlFor(inputs, kRun + "<explanatory_column>age</explanatory_column>\n");
  expectError("age\n0\n1\n2\n", noFile, "<explanatory_column> is given but <covariates_file> is not");
  std::string both = xmlFor(inputs, kRun + "<covariates_file>c.csv</covariates_file><explanatory_column>age"
                                           "</explanatory_column>\n");
  expectError("age\n0\n1\n2\n", both, "both <explanatory_variable> and <covariates_file> give the explanatory variable");
  expectError("age\n0\n1\n2\n", covariatesXml(inputs, "c.csv", kRun + "<timepts_per_subject>1</timepts_per_subject>"),
              "<timepts_per_subject> with <covariates_file>");
  expectError("age\n0\n1\n2\n", covariatesXml(inputs, "c.csv", kRun + "<shape_model>mixed_effects</shape_model>"),
              csvPath + ":1: <shape_model> mixed_effects needs a `subject` column");
}
