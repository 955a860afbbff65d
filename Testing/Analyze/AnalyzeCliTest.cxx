// pssm-analyze end to end: the reference system's ellipsoid particles, groups, and every kind of
// bad input (exit 2 with a message naming the problem, no NaN anywhere).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  EXPECT_NE(slurp(dir_ / "t1" / "analysis.json").find("\"particles_per_domain\":[128,128]"), std::string::npos);
  // 4 shapes -> 3 rows.
  const std::string csv = slurp(dir_ / "t1" / "evaluation_standard.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}
