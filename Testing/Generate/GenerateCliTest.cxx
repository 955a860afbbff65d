// pssm-generate end to end: exit codes and messages, nothing written on bad input, byte-identical
// reruns, geometry in the written files, overwrite protection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <sstream>
#include <unistd.h>

#include "pssm/IO/ImageIO.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"

namespace fs = std::filesystem;

namespace {

const std::string kTool = std::string(PSSM_TOOL_DIR) + "/pssm-generate";
const std::string kBad = std::string(PSSM_SOURCE_DIR) + "/Testing/Generate/data/bad";
const std::string kExample = std::string(PSSM_SOURCE_DIR) + "/Examples/default/generate.xml";

struct ToolRun {
  int code;
  std::string err, out;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class GenerateCli : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pssm-generate-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ToolRun run(const std::string& args) {
    const std::string cmd = kTool + " " + args + " >" + (dir_ / "stdout.txt").string() + " 2>" + (dir_ / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir_ / "stderr.txt"), slurp(dir_ / "stdout.txt")};
  }
  fs::path dir_;
};

}  // namespace

TEST_F(GenerateCli, ValidateAcceptsTheDefaultExampleAndWritesNothing) {
  const ToolRun r = run(kExample + " --validate --output-dir " + (dir_ / "cohort").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("<family>ellipsoid</family>"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "cohort"));
}

TEST_F(GenerateCli, DumpedParametersReadBackIdentical) {
  const fs::path d1 = dir_ / "d1.xml", d2 = dir_ / "d2.xml";
  ASSERT_EQ(run(kExample + " --seed 11 --dump-params " + d1.string()).code, 0);
  ASSERT_EQ(run(d1.string() + " --dump-params " + d2.string()).code, 0);
  EXPECT_EQ(slurp(d1), slurp(d2));
  EXPECT_NE(slurp(d1).find("<seed>11</seed>"), std::string::npos);  // the flag overrides the file
}

// "... expect <line> [<word>] ...": the line number and the optional word of a bad file's first
// line. (Parsed by hand: std::regex trips GCC 12's -Wmaybe-uninitialized in the sanitizer build.)
static bool parseExpectComment(const std::string& text, std::string& line, std::string& word) {
  const auto at = text.find("expect ");
  if (at == std::string::npos) return false;
  std::size_t i = at + 7;
  auto isWord = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  line.clear();
  word.clear();
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) line += text[i++];
  if (line.empty()) return false;
  if (i < text.size() && text[i] == ' ') ++i;
  while (i < text.size() && isWord(text[i])) word += text[i++];
  return true;
}

TEST_F(GenerateCli, EveryBadFileExitsTwoNamingFileAndLineAndWritesNothing) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kBad)) {
    const std::string path = entry.path().string();
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    std::string line, word;
    ASSERT_TRUE(parseExpectComment(first, line, word)) << path;
    const ToolRun r = run(path + " --output-dir " + (dir_ / "out").string());
    EXPECT_EQ(r.code, 2) << path << "\n" << r.err;
    EXPECT_NE(r.err.find(path + ":" + line + ":"), std::string::npos) << "expected " << path << ":" << line << "\n" << r.err;
    if (!word.empty()) {
      EXPECT_NE(r.err.find(word), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / "out")) << path;
    ++files;
  }
  EXPECT_GE(files, 17);  // family-specific checks; the generic classes are in Testing/BadParameters
}

TEST_F(GenerateCli, BadFlagsExitTwo) {
  ToolRun r = run("--family cube --output-dir " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'cube' is not one of"), std::string::npos) << r.err;
  r = run("--count -4 --output-dir " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--count"), std::string::npos) << r.err;
  r = run("--no-such-flag");
  EXPECT_EQ(r.code, 2);
  r = run("--count 3");  // no output directory
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no output directory"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(GenerateCli, SameSeedGivesByteIdenticalFilesWhateverTheThreads) {
  for (const char* family : {"ellipsoid", "box_bump_2d", "coffee_bean", "fingers_2d", "fingers_3d"}) {
    const std::string base = std::string("--family ") + family + " --count 3 -q --seed 5 --output-dir ";
    ASSERT_EQ(run(base + (dir_ / family / "a").string() + " --threads 1").code, 0);
    ASSERT_EQ(run(base + (dir_ / family / "b").string() + " --threads 2").code, 0);
    ASSERT_EQ(run(std::string("--family ") + family + " --count 3 -q --seed 6 --output-dir " + (dir_ / family / "c").string()).code, 0);
    int compared = 0;
    for (const auto& e : fs::directory_iterator(dir_ / family / "a")) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(slurp(e.path()), slurp(dir_ / family / "b" / name)) << family << " " << name;
      ++compared;
    }
    EXPECT_GE(compared, 8);
    EXPECT_NE(slurp(dir_ / family / "a" / "cohort.csv"), slurp(dir_ / family / "c" / "cohort.csv"));
    const std::string first = std::string(family) + "_000.nrrd";
    EXPECT_NE(slurp(dir_ / family / "a" / first), slurp(dir_ / family / "c" / first)) << family;
  }
}

TEST_F(GenerateCli, WrittenImagesKeepTheGridAndPointsReadBack) {
  const fs::path params = dir_ / "p.xml";
  std::ofstream(params) << "<family>torus</family>\n<count>3</count>\n<spacing>0.8 0.9 1.1</spacing>\n"
                           "<size>150 134 40</size>\n<origin>-60 -60 -22</origin>\n<image_extension>.nii.gz</image_extension>\n"
                           "<write_meshes>1</write_meshes>\n<ground_truth_points>64</ground_truth_points>\n";
  const ToolRun r = run(params.string() + " -q --output-dir " + (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const pssm::ImageInfo info = pssm::readImageInfo((dir_ / "out" / "torus_001.nii.gz").string());
  EXPECT_EQ(info.dimension, 3u);
  EXPECT_EQ(info.size[0], 150u);
  EXPECT_EQ(info.size[2], 40u);
  EXPECT_NEAR(info.spacing[1], 0.9, 1e-6);
  EXPECT_NEAR(info.origin[0], -60, 1e-5);
  EXPECT_NEAR(info.origin[2], -22, 1e-5);
  EXPECT_EQ(pssm::readParticles((dir_ / "out" / "torus_001.particles").string()).rows(), 64);
  EXPECT_GT(pssm::readMesh((dir_ / "out" / "torus_001.vtk").string()).numFaces(), 100);
  const std::string csv = slurp(dir_ / "out" / "cohort.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "name,group,t,R,r,segmentation,mesh,particles");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST_F(GenerateCli, SegmentationMeshesAndMetaImages) {
  const fs::path params = dir_ / "p.xml";
  std::ofstream(params) << "<family>box_bump_3d</family>\n<count>2</count>\n<image_extension>.mha</image_extension>\n"
                           "<write_meshes>1</write_meshes>\n<mesh_source>segmentation</mesh_source>\n"
                           "<mesh_extension>.ply</mesh_extension>\n";
  const ToolRun r = run(params.string() + " -q --output-dir " + (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(pssm::readImageInfo((dir_ / "out" / "box_bump_3d_001.mha").string()).dimension, 3u);
  EXPECT_GT(pssm::readMesh((dir_ / "out" / "box_bump_3d_001.ply").string()).numFaces(), 100);
}

TEST_F(GenerateCli, RefusesToOverwriteWithoutForce) {
  const std::string args = "--family sphere -q --output-dir " + (dir_ / "out").string();
  ASSERT_EQ(run(args).code, 0);
  const std::string before = slurp(dir_ / "out" / "cohort.csv");
  const ToolRun again = run(args + " --seed 9");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("exists; use --force to overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(run(args + " --force").code, 0);
  EXPECT_EQ(slurp(dir_ / "out" / "cohort.csv"), before);
}

TEST_F(GenerateCli, SavedParametersReproduceTheCohort) {
  ASSERT_EQ(run(kExample + " -q --output-dir " + (dir_ / "a").string()).code, 0);
  ASSERT_EQ(run((dir_ / "a" / "generate-params.xml").string() + " -q --output-dir " + (dir_ / "b").string()).code, 0);
  for (const auto& e : fs::directory_iterator(dir_ / "a"))
    EXPECT_EQ(slurp(e.path()), slurp(dir_ / "b" / e.path().filename())) << e.path();
  // rerunning a cohort's own parameter file into its directory must not overwrite that input
  const fs::path own = dir_ / "a" / "generate-params.xml";
  const std::string before = slurp(own);
  const ToolRun r = run(own.string() + " -q --force --seed 3 --output-dir " + (dir_ / "a").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(slurp(own), before);
}

TEST_F(GenerateCli, FingersWithOverlappingFingersExitTwoWithTheExactMessage) {
  const fs::path params = dir_ / "p.xml";
  std::ofstream(params) << "<family>fingers_2d</family>\n<finger_pitch>12</finger_pitch>\n";
  const ToolRun r = run(params.string() + " --output-dir " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(params.string() + ":2: tag <finger_pitch>: fingers of radius up to 6.5 at pitch 12 leave a gap "
                                         "of -1 at their bases, below <finger_min_gap> 2.5 (the fingers would overlap "
                                         "or nearly touch)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // valid parameters whose every drawn layout converges: exit 2 naming the shape, nothing written
  const ToolRun d = run("--family fingers_3d --output-dir " + (dir_ / "out").string() + " --validate");
  EXPECT_EQ(d.code, 0) << d.err;
  std::ofstream(params) << "<family>fingers_3d</family>\n<finger_radius>6.5 6.5</finger_radius>\n"
                           "<finger_spread>-4</finger_spread>\n<finger_angle_range>1</finger_angle_range>\n";
  const ToolRun bad = run(params.string() + " --output-dir " + (dir_ / "out").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("shape fingers_3d_000: no valid finger layout in 1000 draws (last: fingers "), std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(GenerateCli, FingersCohortFilesAndColumns) {
  const ToolRun r = run(std::string(PSSM_SOURCE_DIR) + "/Testing/Generate/data/fingers_2d.xml -q --count 2 --output-dir " +
                        (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(dir_ / "out" / "cohort.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "name,group,finger_length_1,finger_radius_1,finger_angle_1,finger_curl_1,finger_length_2,finger_radius_2,"
            "finger_angle_2,finger_curl_2,finger_length_3,finger_radius_3,finger_angle_3,finger_curl_3,finger_length_4,"
            "finger_radius_4,finger_angle_4,finger_curl_4,min_gap,segmentation,particles");
  EXPECT_EQ(pssm::readParticles((dir_ / "out" / "fingers_2d_001.particles").string(), 2).rows(), 256);
  const pssm::ImageInfo info = pssm::readImageInfo((dir_ / "out" / "fingers_2d_000.nrrd").string());
  EXPECT_EQ(info.dimension, 2u);
  const std::string summary = slurp(dir_ / "out" / "cohort-summary.txt");
  EXPECT_NE(summary.find("\nground_truth_points 256\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nfinger_redraws "), std::string::npos) << summary;
}
