// pssm-analyze end to end: the reference system's ellipsoid particles, groups, and every kind of
// bad input (exit 2 with a message naming the problem, no NaN anywhere).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "EllipsoidData.h"

namespace fs = std::filesystem;

namespace {

const std::string kTool = std::string(PSSM_TOOL_DIR) + "/pssm-analyze";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct ToolRun {
  int code;
  std::string err;
};

std::vector<std::string> csvRow(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  return f;
}

class AnalyzeCli : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pssm-analyze-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ToolRun run(const std::string& args) {
    const std::string cmd = kTool + " " + args + " >" + (dir_ / "stdout.txt").string() + " 2>" +
                            (dir_ / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "stderr.txt")};
  }
  // An analysis XML listing `files`, with extra tags.
  fs::path writeXml(const std::vector<std::string>& files, const std::string& extra = "") {
    const fs::path xml = dir_ / "analysis.xml";
    std::ofstream o(xml);
    o << "<point_files>\n";
    for (const auto& f : files) o << f << "\n";
    o << "</point_files>\n" << extra;
    return xml;
  }
  fs::path dir_;
};

}  // namespace

TEST_F(AnalyzeCli, EllipsoidPointFilesOnlyWriteBothEvaluationFiles) {
  const auto files = pssm::test::ellipsoidParticleFiles();
  ASSERT_EQ(files.size(), 15u);
  const fs::path out = dir_ / "out";
  const ToolRun r = run(writeXml(files).string() + " --output-dir " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const std::string name : {"evaluation_reference.csv", "evaluation_standard.csv"}) {
    std::ifstream in(out / name);
    ASSERT_TRUE(in) << name;
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "modes,compactness,compactness_se,generalization,generalization_se,specificity,specificity_se");
    int rows = 0;
    while (std::getline(in, line)) {
      const auto f = csvRow(line);
      ASSERT_EQ(f.size(), 7u) << line;
      EXPECT_EQ(f[0], std::to_string(++rows));
      for (std::size_t i = 1; i < 7; ++i) EXPECT_TRUE(std::isfinite(std::stod(f[i]))) << line;
    }
    EXPECT_EQ(rows, 14) << name;
  }
  // The reference system's own test of these files (Testing/ParticlesTests) asserts
  // compactness(1) = 0.99178682878009183 and generalization(1) = 0.19815116412998687.
  std::ifstream in(out / "evaluation_reference.csv");
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto f = csvRow(line);
  EXPECT_NEAR(std::stod(f[1]), 0.99178682878009183, 1e-12 * 0.99178682878009183);
  EXPECT_NEAR(std::stod(f[3]), 0.19815116412998687, 1e-12 * 0.19815116412998687);
  EXPECT_NEAR(std::stod(f[5]), 0.262809, 0.1);  // their tolerance for specificity
  // 17 significant digits.
  EXPECT_EQ(f[1].size(), std::string("0.99178682878009161").size()) << f[1];
  // Tables for R/Python users, mode shapes, and nowhere a NaN.
  for (const std::string name : {"pca_eigenvalues.csv", "pca_scores.csv", "pca_modes.csv", "analysis.json",
                                 "mean_shape.particles", "modes/mode_1_-2sd.particles", "modes/mode_1_+2sd.particles"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_regular_file()) continue;
    const auto ext = e.path().extension().string();
    if (ext != ".csv" && ext != ".json" && ext != ".particles") continue;
    const std::string text = slurp(e.path());
    EXPECT_EQ(text.find("nan"), std::string::npos) << e.path();
    EXPECT_EQ(text.find("inf"), std::string::npos) << e.path();
  }
}

TEST_F(AnalyzeCli, GroupsGiveTestsTablesAndGroupMeans) {
  const auto files = pssm::test::ellipsoidParticleFiles();
  const fs::path out = dir_ / "groups";
  const ToolRun r = run(writeXml(files, "<group_ids>a a a a a a a b b b b b b b b</group_ids>\n"
                                        "<permutations>199</permutations><particle_permutations>99"
                                        "</particle_permutations>\n<output_dir>groups</output_dir>\n")
                            .string() +
                        " --no-report");
  ASSERT_EQ(r.code, 0) << r.err;  // output_dir relative to the XML's folder
  std::ifstream in(out / "group_tests.csv");
  ASSERT_TRUE(in);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  const auto f = csvRow(row);
  ASSERT_GE(f.size(), 13u);
  EXPECT_EQ(f[0], "a");
  EXPECT_EQ(f[1], "b");
  EXPECT_EQ(f[2], "7");
  EXPECT_EQ(f[3], "8");
  const double permP = std::stod(f[10]);
  EXPECT_GE(permP, 1.0 / 200);
  EXPECT_LE(permP, 1.0);
  EXPECT_TRUE(fs::exists(out / "group_a_vs_b_particles.csv"));
  EXPECT_TRUE(fs::exists(out / "group_mean_a.particles"));
  EXPECT_TRUE(fs::exists(out / "group_mean_b.particles"));
}

TEST_F(AnalyzeCli, CovariatesFileGivesGroupsAndRegressions) {
  auto files = pssm::test::ellipsoidParticleFiles();
  files.resize(8);
  std::ofstream csv(dir_ / "covariates.csv");
  csv << "subject,group,age,constant\n";
  for (std::size_t i = 0; i < files.size(); ++i)
    csv << fs::path(files[i]).stem().string() << "," << (i < 4 ? "young" : "old") << "," << 20 + 3 * i << ",1\n";
  csv.close();
  const ToolRun r = run(writeXml(files, "<covariates_file>covariates.csv</covariates_file>\n<permutations>99"
                                        "</permutations><particle_permutations>49</particle_permutations>\n")
                            .string() +
                        " --no-report --output-dir " + (dir_ / "cov").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("covariate 'constant' is constant"), std::string::npos) << r.err;
  const std::string tests = slurp(dir_ / "cov" / "regression_tests.csv");
  EXPECT_EQ(tests.rfind("covariate,r_squared,f_statistic,permutation_p_value,permutations\nage,", 0), 0u) << tests;
  EXPECT_TRUE(fs::exists(dir_ / "cov" / "regression_age.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "cov" / "regression_age_intercept.particles"));
  EXPECT_NE(slurp(dir_ / "cov" / "group_tests.csv").find("young,old,4,4"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "cov" / "pca_scores.csv").find("subject,group,age,constant,mode_1"), std::string::npos);
}

TEST_F(AnalyzeCli, BadInputExitsTwoWithAClearMessage) {
  auto files = pssm::test::ellipsoidParticleFiles();
  files.resize(4);
  auto expectError = [&](const fs::path& xml, const std::string& needle) {
    const ToolRun r = run(xml.string() + " --output-dir " + (dir_ / "bad").string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad" / "evaluation_reference.csv"));
  };
  // Fewer than 3 shapes.
  expectError(writeXml({files[0], files[1]}), "need at least 3 shapes");
  // Group ids not matching the files.
  expectError(writeXml(files, "<group_ids>1 1 2</group_ids>\n"), "3 group ids for 4 shapes");
  // A group with one member.
  expectError(writeXml(files, "<group_ids>1 1 1 2</group_ids>\n"), "group '2' has 1 member");
  // Particle counts differing across files.
  {
    std::ifstream in(files[2]);
    std::ofstream o(dir_ / "short.particles");
    std::string line;
    for (int i = 0; i < 100 && std::getline(in, line); ++i) o << line << "\n";
  }
  expectError(writeXml({files[0], files[1], (dir_ / "short.particles").string(), files[3]}), "short.particles");
  // NaN in a file: named with its line.
  {
    std::ofstream o(dir_ / "nan.particles");
    o << slurp(files[0]);
    o << "nan 1 2\n";
  }
  expectError(writeXml({files[0], files[1], (dir_ / "nan.particles").string()}), "nan.particles:");
  // Zero variance: the same shape three times.
  expectError(writeXml({files[0], files[0], files[0]}), "zero variance");
  // Missing file.
  expectError(writeXml({files[0], files[1], (dir_ / "missing.particles").string()}), "missing.particles");
}

TEST_F(AnalyzeCli, ByteIdenticalWhateverTheThreadCountAndMultiDomain) {
  // 6 files as 3 shapes of 2 domains each; groups need >= 2 members, so no groups here.
  auto files = pssm::test::ellipsoidParticleFiles();
  files.resize(8);
  const fs::path xml = writeXml(files, "<domains_per_shape>2</domains_per_shape>\n<specificity_samples>100"
                                       "</specificity_samples>\n<parallel_analysis_permutations>20"
                                       "</parallel_analysis_permutations>\n");
  ASSERT_EQ(run(xml.string() + " --no-report --threads 1 --output-dir " + (dir_ / "t1").string()).code, 0);
  const ToolRun r2 = run(xml.string() + " --no-report --threads 2 --output-dir " + (dir_ / "t2").string());
  ASSERT_EQ(r2.code, 0) << r2.err;
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "t1")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir_ / "t1");
    EXPECT_EQ(slurp(e.path()), slurp(dir_ / "t2" / rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 10);
  EXPECT_TRUE(fs::exists(dir_ / "t1" / "mean_shape_domain0.particles"));
  EXPECT_TRUE(fs::exists(dir_ / "t1" / "mean_shape_domain1.particles"));
  const auto summary = nlohmann::json::parse(slurp(dir_ / "t1" / "analysis.json"));
  EXPECT_EQ(summary.at("particles_per_domain"), nlohmann::json::array({128, 128}));
  EXPECT_EQ(summary.at("domains_per_shape"), 2);
  EXPECT_EQ(summary.at("particles"), 256);
  // 4 shapes -> 3 rows.
  const std::string csv = slurp(dir_ / "t1" / "evaluation_standard.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

namespace {

// A pssm-generate -> pssm-groom -> optimize-like cohort on disk: per shape s an ellipsoid's
// Fibonacci ground truth gt/ell_0s.particles in the "segmentation" frame, centred at c_s; the
// groom transform groomed/ell_0s_DT.transform.txt (groomed -> segmentation: + c_s); and local
// particles p/ell_0s_DT_local.particles in the groomed frame = every 4th ground-truth point - c_s,
// on shape `shifted` taken `shift` rows further on.
void writeGroundTruthCohort(const fs::path& dir, int shapes, int shifted = -1, int shift = 0) {
  for (const char* sub : {"gt", "groomed", "p"}) fs::create_directories(dir / sub);
  const double kPi = 3.14159265358979323846;
  const int n = 256;
  for (int s = 0; s < shapes; ++s) {
    const double a = 12 + s, b = 10 - 0.5 * s, c = 7 + 0.3 * s;
    const double cx = 30 + 4.0 * s, cy = -20 + 2.5 * s, cz = 11 - 1.5 * s;
    std::vector<std::array<double, 3>> g(n);
    for (int k = 0; k < n; ++k) {
      const double z = 1 - (2.0 * k + 1) / n, phi = k * kPi * (3 - std::sqrt(5.0)), r = std::sqrt(1 - z * z);
      g[std::size_t(k)] = {a * r * std::cos(phi) + cx, b * r * std::sin(phi) + cy, c * z + cz};
    }
    const std::string name = "ell_0" + std::to_string(s);
    std::ofstream gt(dir / "gt" / (name + ".particles"));
    gt.precision(17);
    for (const auto& x : g) gt << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
    std::ofstream t(dir / "groomed" / (name + "_DT.transform.txt"));
    t.precision(17);
    t << "1 0 0 " << cx << "\n0 1 0 " << cy << "\n0 0 1 " << cz << "\n0 0 0 1\n";
    std::ofstream p(dir / "p" / (name + "_DT_local.particles"));
    p.precision(17);
    for (int i = 0; i < n / 4; ++i) {
      const auto& x = g[std::size_t((4 * i + (s == shifted ? shift : 0)) % n)];
      p << x[0] - cx << ' ' << x[1] - cy << ' ' << x[2] - cz << '\n';
    }
  }
}

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

}  // namespace

TEST_F(AnalyzeCli, CorrespondenceErrorOnlyFromDirectoriesUndoesTheGroomTransform) {
  writeGroundTruthCohort(dir_, 5);
  const std::string common = "--correspondence-error --particles " + (dir_ / "p").string() + " --ground-truth " +
                             (dir_ / "gt").string();
  ToolRun r = run(common + " --ground-truth-transforms " + (dir_ / "groomed").string() + " -o " + (dir_ / "ok").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string out = slurp(dir_ / "stdout.txt");
  EXPECT_NE(out.find("correspondence error (mean spacings): median "), std::string::npos) << out;
  EXPECT_NE(out.find("(5 shapes x 64 particles, 256 ground-truth points)"), std::string::npos) << out;
  const auto json = readJson(dir_ / "ok" / "correspondence_error.json");
  EXPECT_LT(json.at("max").get<double>(), 1e-9) << json;
  EXPECT_EQ(json.at("uncovered_fraction_max").get<double>(), 0.0) << json;
  EXPECT_EQ(json.at("shapes"), 5);
  EXPECT_EQ(json.at("particles"), 64);
  ASSERT_EQ(json.at("ground_truth_files").size(), 5u);
  EXPECT_EQ(json["ground_truth_files"][4], (dir_ / "gt" / "ell_04.particles").string());
  EXPECT_EQ(json.at("transform_files").size(), 5u);
  std::ifstream csv(dir_ / "ok" / "correspondence_error.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "particle,error,spread,max_deviation,worst_shape,reference_x,reference_y,reference_z");
  int rows = 0;
  while (std::getline(csv, line)) {
    const auto f = csvRow(line);
    ASSERT_EQ(f.size(), 8u) << line;
    EXPECT_EQ(f[0], std::to_string(rows++));
    EXPECT_LT(std::stod(f[1]), 1e-9) << line;
  }
  EXPECT_EQ(rows, 64);
  const std::string coverage = slurp(dir_ / "ok" / "correspondence_coverage.csv");
  EXPECT_EQ(coverage.rfind("subject,shape_error,mean_spacing,uncovered_fraction,largest_gap,particle_file,"
                           "ground_truth_file\nell_00_DT_local,", 0), 0u) << coverage;
  EXPECT_NE(coverage.find((dir_ / "gt" / "ell_04.particles").string()), std::string::npos) << coverage;
  // The same files for any thread count.
  ASSERT_EQ(run(common + " --ground-truth-transforms " + (dir_ / "groomed").string() + " --threads 1 -o " +
                (dir_ / "t1").string()).code, 0);
  for (const std::string name : {"correspondence_error.csv", "correspondence_coverage.csv", "correspondence_error.json"})
    EXPECT_EQ(slurp(dir_ / "t1" / name), slurp(dir_ / "ok" / name)) << name;
  // Without the transforms the frames differ by the centring translation: a large error.
  r = run(common + " -o " + (dir_ / "noxf").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto noTransforms = readJson(dir_ / "noxf" / "correspondence_error.json");
  EXPECT_GT(noTransforms.at("median").get<double>(), 0.5);
  EXPECT_TRUE(noTransforms.at("transform_files").empty());
}

TEST_F(AnalyzeCli, CorrespondenceErrorInTheAnalysisJsonAndTheReport) {
  const int shapes = 4, shifted = 2, shift = 1;
  writeGroundTruthCohort(dir_, shapes, shifted, shift);
  std::string gt = "<ground_truth_files>\n", local = "<ground_truth_point_files>\n", xf = "<ground_truth_transforms>\n";
  std::vector<std::string> points;
  for (int s = 0; s < shapes; ++s) {
    const std::string name = "ell_0" + std::to_string(s);
    points.push_back((dir_ / "p" / (name + "_DT_local.particles")).string());
    gt += "gt/" + name + ".particles\n";
    local += "p/" + name + "_DT_local.particles\n";
    xf += "groomed/" + name + "_DT.transform.txt\n";
  }
  const fs::path xml = writeXml(points, gt + "</ground_truth_files>\n" + local + "</ground_truth_point_files>\n" + xf +
                                            "</ground_truth_transforms>\n<specificity_samples>50</specificity_samples>\n"
                                            "<parallel_analysis_permutations>10</parallel_analysis_permutations>\n");
  const ToolRun r = run(xml.string() + " --output-dir " + (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = readJson(dir_ / "out" / "analysis.json");
  const auto& ce = json.at("correspondence_error");
  ASSERT_TRUE(ce.is_object()) << json;
  EXPECT_EQ(ce.at("shapes"), 4);
  EXPECT_EQ(ce.at("particles"), 64);
  EXPECT_EQ(ce.at("ground_truth_points"), 256);
  EXPECT_EQ(ce.at("subjects").size(), 4u);
  // One shape of 4 one ground-truth row off: every particle has the spread |d| sqrt(3)/4, and
  // consecutive Fibonacci rows are far apart on the surface (the golden angle), so |d| is several
  // particle spacings.
  const double median = ce.at("median").get<double>();
  EXPECT_GT(median, 1.0);
  const std::string csv = slurp(dir_ / "out" / "correspondence_error.csv");
  EXPECT_NE(csv.find(",ell_02_DT_local,"), std::string::npos);  // the shifted shape is the worst
  EXPECT_EQ(csv.find(",ell_00_DT_local,"), std::string::npos);
  const std::string html = slurp(dir_ / "out" / "report.html");
  EXPECT_NE(html.find("<h2 id=\"correspondence\">Correspondence error</h2>"), std::string::npos);
  EXPECT_NE(html.find("report_files/correspondence_error_histogram.svg"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report_files" / "correspondence_error_map_12.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report_files" / "correspondence_error_map_13.svg"));
}

TEST_F(AnalyzeCli, BadGroundTruthExitsTwoWithTheExactMessage) {
  writeGroundTruthCohort(dir_, 4);
  std::vector<std::string> points, gts;
  for (int s = 0; s < 4; ++s) {
    points.push_back((dir_ / "p" / ("ell_0" + std::to_string(s) + "_DT_local.particles")).string());
    gts.push_back((dir_ / "gt" / ("ell_0" + std::to_string(s) + ".particles")).string());
  }
  auto list = [](const std::string& tag, const std::vector<std::string>& v) {
    std::string o = "<" + tag + ">\n";
    for (const auto& f : v) o += f + "\n";
    return o + "</" + tag + ">\n";
  };
  auto expectError = [&](const fs::path& xml, const std::string& message) {
    const ToolRun r = run(xml.string() + " --output-dir " + (dir_ / "bad").string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("pssm-analyze: error: " + message + "\n"), std::string::npos)
        << "expected '" << message << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad" / "evaluation_reference.csv"));
    EXPECT_FALSE(fs::exists(dir_ / "bad" / "correspondence_error.csv"));
  };
  const std::string xmlPath = (dir_ / "analysis.xml").string();
  // Count mismatch: reported at the tag's line (point_files takes lines 1-6).
  expectError(writeXml(points, list("ground_truth_files", {gts[0], gts[1], gts[2]})),
              xmlPath + ":7: <ground_truth_files> lists 3 files for 4 shapes in point_files (one per shape, same order)");
  expectError(writeXml(points, list("ground_truth_files", gts) + list("ground_truth_transforms", {gts[0]})),
              xmlPath + ":13: <ground_truth_transforms> lists 1 files for 4 shapes in point_files (one per shape, "
                        "same order)");
  // Missing file.
  auto missing = gts;
  missing[1] = (dir_ / "gt" / "nope.particles").string();
  expectError(writeXml(points, list("ground_truth_files", missing)),
              xmlPath + ":7: tag <ground_truth_files>: input file '" + missing[1] + "' does not exist");
  // Dimension mismatch: a 2D ground-truth file for a 3D cohort.
  {
    std::ofstream o(dir_ / "gt2d.particles");
    o << "1 2\n3 4\n5 6\n";
  }
  auto flat = gts;
  flat[3] = (dir_ / "gt2d.particles").string();
  expectError(writeXml(points, list("ground_truth_files", flat)), flat[3] + ":1: expected 3 coordinates, got 2");
  // Unequal point counts.
  {
    std::ofstream o(dir_ / "short.particles");
    o << "1 2 3\n4 5 6\n7 8 9\n";
  }
  auto shortList = gts;
  shortList[2] = (dir_ / "short.particles").string();
  expectError(writeXml(points, list("ground_truth_files", shortList)),
              shortList[2] + ": has 3 ground-truth points but '" + gts[0] +
                  "' has 256 (row k of every ground-truth file must be the same parameter value)");
  // Standalone mode: no matching file in the directory.
  fs::remove(dir_ / "gt" / "ell_02.particles");
  const ToolRun r = run("--correspondence-error --particles " + (dir_ / "p").string() + " --ground-truth " +
                        (dir_ / "gt").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("pssm-analyze: error: --ground-truth: no file in " + (dir_ / "gt").string() +
                       " matches particle file " + (dir_ / "p" / "ell_02_DT_local.particles").string()),
            std::string::npos) << r.err;
}

// The time-trend test on given particles: regression.json from <explanatory_variable>, the same
// numbers from <covariates_file> + <explanatory_column>, and with repeated subject ids the
// mixed-effects files; an unknown column is exit 2 naming the CSV's header line.
TEST_F(AnalyzeCli, ExplanatoryVariableWritesRegressionJson) {
  auto files = pssm::test::ellipsoidParticleFiles();
  files.resize(9);
  std::string values;
  for (std::size_t i = 0; i < files.size(); ++i) values += std::to_string(double(i) * 0.5) + " ";
  const std::string quick = "<permutations>199</permutations><particle_permutations>9</particle_permutations>\n"
                            "<specificity_samples>20</specificity_samples>\n";
  const ToolRun a = run(writeXml(files, quick + "<explanatory_variable>" + values + "</explanatory_variable>\n").string() +
                        " --no-report --output-dir " + (dir_ / "ev").string());
  ASSERT_EQ(a.code, 0) << a.err;
  const auto j = nlohmann::json::parse(slurp(dir_ / "ev" / "regression.json"));
  for (const char* key : {"r_squared", "f_statistic", "p_parametric", "p_permutation", "permutations", "modes",
                          "p_value_definition"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("permutations"), 199);
  EXPECT_EQ(j.at("modes"), 2);
  EXPECT_EQ(j.at("explanatory_variable"), "explanatory_variable");
  const double r2 = j.at("r_squared").get<double>(), f = j.at("f_statistic").get<double>();
  EXPECT_NEAR(f, r2 / ((1 - r2) / 7.0), 1e-9 * f);
  EXPECT_DOUBLE_EQ(j.at("p_permutation").get<double>(), (j.at("permutations_exceeding").get<int>() + 1) / 200.0);
  std::cout << "ellipsoids, t = 0.5 i: R^2 " << r2 << ", F " << f << ", p_parametric " << j.at("p_parametric")
            << ", p_permutation " << j.at("p_permutation") << "\n";
  EXPECT_FALSE(fs::exists(dir_ / "ev" / "mixed_effects.json"));

  // the same t from a covariates column: the same test; ids repeated: + mixed effects
  std::ofstream csv(dir_ / "visits.csv");
  csv << "shape,subject,t\n";
  for (std::size_t i = 0; i < files.size(); ++i)
    csv << fs::path(files[i]).stem().string() << ",id" << i % 3 << "," << double(i) * 0.5 << "\n";
  csv.close();
  const ToolRun b = run(writeXml(files, quick + "<covariates_file>visits.csv</covariates_file><explanatory_column>t"
                                               "</explanatory_column>\n")
                            .string() +
                        " --no-report --output-dir " + (dir_ / "cov").string());
  ASSERT_EQ(b.code, 0) << b.err;
  const auto k = nlohmann::json::parse(slurp(dir_ / "cov" / "regression.json"));
  EXPECT_EQ(k.at("explanatory_variable"), "t");
  EXPECT_EQ(k.at("r_squared"), j.at("r_squared"));
  EXPECT_EQ(k.at("p_permutation"), j.at("p_permutation"));
  const auto m = nlohmann::json::parse(slurp(dir_ / "cov" / "mixed_effects.json"));
  EXPECT_EQ(m.at("subjects"), nlohmann::json::array({"id0", "id1", "id2"}));
  EXPECT_GT(m.at("v_epsilon").get<double>(), 0.0);
  std::cout << "mixed effects, 3 subjects x 3: v_epsilon " << m.at("v_epsilon") << "\n";
  for (const char* f2 : {"slope", "intercept", "sloperand", "interceptrand"}) EXPECT_TRUE(fs::exists(dir_ / "cov" / f2));

  const ToolRun c = run(writeXml(files, "<covariates_file>visits.csv</covariates_file><explanatory_column>age"
                                        "</explanatory_column>\n")
                            .string() +
                        " --no-report --output-dir " + (dir_ / "bad").string());
  EXPECT_EQ(c.code, 2) << c.err;
  EXPECT_NE(c.err.find("visits.csv:1: no numeric column 'age' (numeric columns: t)"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "regression.json"));
}
