// pssm-groom as a user runs it: exit codes, messages, outputs.
#include <cstdlib>
#include <fstream>

#include "GroomTestSupport.h"
#include "pssm/IO/ParticleFile.h"

using namespace pssm;
using namespace pssm::test;

namespace {
struct CliRun {
  int code;
  std::string out, err;
};
CliRun groomCli(const TempDir& dir, const std::string& args) {
  const std::string o = dir.file("stdout.txt"), e = dir.file("stderr.txt");
  const std::string cmd = "cd '" + dir.path.string() + "' && '" + std::string(PSSM_TOOL_DIR) + "/pssm-groom' " + args +
                          " >'" + o + "' 2>'" + e + "'";
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  CliRun r{WEXITSTATUS(status), slurp(o), slurp(e)};
  std::filesystem::remove(o);
  std::filesystem::remove(e);
  return r;
}

void writeV14Cohort(const TempDir& dir, int n, bool bad = false) {
  std::string inputs, outputs;
  for (int i = 0; i < n; ++i) {
    GridSpec g;
    g.size[0] = g.size[1] = g.size[2] = 24;
    g.origin[0] = -12 + i;
    const std::string name = "t" + std::to_string(i);
    writeImage<3>(dir.file(name + ".nrrd"), voxelize(g, ellipsoid(i, 12, 12, 7 + i, 5, 4)).GetPointer());
    inputs += name + ".nrrd\n";
    outputs += name + "_DT.nrrd\n";
  }
  if (bad) std::ofstream(dir.file("t1.nrrd"), std::ios::trunc) << "garbage";
  std::ofstream(dir.file("t.groom.xml")) << "<?xml version=\"1.0\"?>\n<background>0.0</background>\n<foreground>1.0</foreground>\n"
                                            "<pad>4</pad>\n<transform_file>t.transform</transform_file>\n"
                                            "<antialias_iterations>20</antialias_iterations>\n<blur_sigma>1</blur_sigma>\n"
                                            "<inputs>\n" + inputs + "</inputs>\n<outputs>\n" + outputs + "</outputs>\n";
}
const std::string kTools = "isolate hole_fill center auto_crop antialias fastmarching blur";
}  // namespace

TEST(GroomCli, V14FileRunsWithToolsOnTheCommandLine) {
  TempDir dir("cli-v14");
  writeV14Cohort(dir, 3);
  const CliRun r = groomCli(dir, "-q t.groom.xml " + kTools);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "groomed 3 of 3 subjects; report " + dir.file("groom_report.csv") + "\n");
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("t" + std::to_string(i) + "_DT.nrrd")));
    EXPECT_TRUE(std::filesystem::exists(dir.file("t" + std::to_string(i) + "_DT.transform.txt")));
  }
  EXPECT_EQ(readTransformFile(dir.file("t.transform")).size(), 3u);
}

TEST(GroomCli, BadSubjectStopsBeforeWritingAndExitsTwo) {
  TempDir dir("cli-bad");
  writeV14Cohort(dir, 3, true);
  const CliRun r = groomCli(dir, "-q t.groom.xml " + kTools);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("pssm-groom: error: groom failed for 1 of 3 subjects while reading headers; nothing was written"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("pssm-groom: error: subject t1 (" + dir.file("t1.nrrd") + "): "), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("t0_DT.nrrd")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("t.transform")));
  // with --keep-going the others are groomed and the failure is listed; exit 2 still tells the user
  const CliRun k = groomCli(dir, "-q --keep-going t.groom.xml " + kTools);
  EXPECT_EQ(k.code, 2);
  EXPECT_TRUE(std::filesystem::exists(dir.file("t0_DT.nrrd")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("t2_DT.nrrd")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("t1_DT.nrrd")));
  EXPECT_NE(k.err.find("subject t1"), std::string::npos);
}

TEST(GroomCli, UsageErrors) {
  TempDir dir("cli-usage");
  writeV14Cohort(dir, 2);
  EXPECT_EQ(groomCli(dir, "t.groom.xml").code, 2);
  const CliRun u = groomCli(dir, "t.groom.xml isolate wobble");
  EXPECT_EQ(u.code, 2);
  EXPECT_NE(u.err.find("v1.4 tool 'wobble' is not supported"), std::string::npos) << u.err;
  EXPECT_EQ(groomCli(dir, "missing.xml isolate").code, 2);
  const CliRun v = groomCli(dir, "--validate t.groom.xml " + kTools);
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.out.find("steps: binarize isolate fill_holes center crop antialias distance blur"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("t0_DT.nrrd")));
}
