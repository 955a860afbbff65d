// pssm-groom as a user runs it: exit codes, messages, outputs.
#include <cstdlib>
#include <fstream>

#include "GroomTest2DSupport.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Image/Geometry.h"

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

// ---- the v1.4 layout on 2D inputs ------------------------------------------------------------------
namespace {
/// Discs of radius 9 + i, off the lattice, each in its own 32 x 30 image with a different origin.
std::vector<Shape2> writeV14Cohort2D(const TempDir& dir, int n, const std::string& tools = "") {
  std::string inputs, outputs;
  std::vector<Shape2> shapes;
  for (int i = 0; i < n; ++i) {
    const Grid2 g = grid2(-16 + 2 * i, 3 - i, 32, 30);
    shapes.push_back(disc(-0.3 + 2 * i, 18.4 - i, 9 + i));
    const std::string name = "c" + std::to_string(i);
    writeImage<2>(dir.file(name + ".nrrd"), rasterize(g, shapes.back()).GetPointer());
    inputs += name + ".nrrd\n";
    outputs += name + "_DT.nrrd\n";
  }
  std::ofstream(dir.file("c.groom.xml")) << "<?xml version=\"1.0\"?>\n<background>0.0</background>\n<foreground>1.0</foreground>\n"
                                            "<pad>5</pad>\n<transform_file>c.transform</transform_file>\n"
                                            "<antialias_iterations>50</antialias_iterations>\n<blur_sigma>1</blur_sigma>\n"
                                            "<inputs>\n" + inputs + "</inputs>\n<outputs>\n" + outputs + "</outputs>\n";
  return shapes;
}
}  // namespace

TEST(GroomCli, V14FileRunsOn2DInputs) {
  TempDir dir("cli-v14-2d");
  const auto shapes = writeV14Cohort2D(dir, 3);
  const CliRun r = groomCli(dir, "-q --threads 2 c.groom.xml isotropic " + kTools + " auto_pad");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "groomed 3 of 3 subjects; report " + dir.file("groom_report.csv") + "\n");
  const auto transforms = readTransformFile(dir.file("c.transform"));
  ASSERT_EQ(transforms.size(), 3u);
  ImageGrid<2> first;
  for (int i = 0; i < 3; ++i) {
    const std::string out = dir.file("c" + std::to_string(i) + "_DT.nrrd");
    ASSERT_EQ(readImageInfo(out).dimension, 2u);
    auto dt = readImage<2>(out);
    const auto g = gridOf<2>(dt.GetPointer());
    if (i == 0) first = g;
    EXPECT_TRUE(g == first) << i;  // auto_crop: one grid (then padded alike)
    const Matrix4 T = readTransformText(dir.file("c" + std::to_string(i) + "_DT.transform.txt"));
    EXPECT_TRUE(T.isApprox(transforms[std::size_t(i)], 1e-12));
    double mean = 0;
    const double worst = contourDeviation(dt.GetPointer(), T, shapes[std::size_t(i)], &mean);
    std::cout << "v1.4 2D disc r=" << 9 + i << ": zero contour vs circle max " << worst << " mean " << mean << " px\n";
    // the v1.4 antialias is unshifted: its boundary stays within the pixels' band
    EXPECT_LT(worst, 0.5) << i;
  }
  // the same run on one thread writes the same bytes
  auto bytesOf = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string before = bytesOf(dir.file("c1_DT.nrrd")) + bytesOf(dir.file("c.transform"));
  ASSERT_EQ(groomCli(dir, "-q --threads 1 c.groom.xml isotropic " + kTools + " auto_pad").code, 0);
  EXPECT_EQ(bytesOf(dir.file("c1_DT.nrrd")) + bytesOf(dir.file("c.transform")), before);
}

/// Exit 2 and `line` among the error lines.
void expectError(const CliRun& r, const std::string& line) {
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("pssm-groom: error: " + line), std::string::npos) << r.err;
}

TEST(GroomCli, Bad2DInputsExitTwoAndNameTheFile) {
  TempDir dir("cli-bad-2d");
  writeV14Cohort2D(dir, 2);
  writeImage<2>(dir.file("c1.nrrd"), rasterize(grid2(0, 0, 16, 16), disc(8, 8, -1)).GetPointer());
  expectError(groomCli(dir, "-q c.groom.xml " + kTools),
              "subject c1 (" + dir.file("c1.nrrd") + "): empty segmentation: no voxel has the label 1");
  EXPECT_FALSE(std::filesystem::exists(dir.file("c0_DT.nrrd")));
  // a native file whose step has no 2D meaning
  writeV14Cohort2D(dir, 2);
  std::ofstream(dir.file("g.xml")) << "<groom>\n<inputs>c0.nrrd c1.nrrd</inputs>\n<output_dir>out</output_dir>\n<steps>\n"
                                      "<center/>\n<reflect><axis>Z</axis><subjects>c1</subjects></reflect>\n<distance/>\n"
                                      "</steps>\n</groom>\n";
  const std::string refusal = "subject c0 (" + dir.file("c0.nrrd") +
                              "): groom step 3 'reflect' cannot run on this 2D image: axis Z has no meaning in a 2D "
                              "image";
  expectError(groomCli(dir, "-q g.xml"), refusal);
  expectError(groomCli(dir, "--validate g.xml"), refusal);  // found by the dry run too
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}
