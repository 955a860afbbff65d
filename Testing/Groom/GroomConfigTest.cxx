#include <fstream>

#include "GroomTestSupport.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Groom/GroomConfig.h"

using namespace pssm;
using namespace pssm::test;

namespace {
void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string parseErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParseError& e) {
    return e.issues().front().format();
  }
  return "no error";
}

void writeSegs(const TempDir& dir, int n) {
  GridSpec g;
  g.size[0] = g.size[1] = g.size[2] = 16;
  std::filesystem::create_directories(dir.path / "segs");
  for (int i = 0; i < n; ++i)
    writeImage<3>(dir.file("segs/s" + std::to_string(i) + ".nrrd"), voxelize(g, sphere(8, 8, 8, 4)).GetPointer());
}
}  // namespace

TEST(GroomConfig, NativeFileWithFolderAndGlob) {
  TempDir dir("native");
  writeSegs(dir, 3);
  writeText(dir.file("segs/notes.txt"), "ignored");
  writeText(dir.file("g.xml"), R"(<groom>
  <input_dir>segs</input_dir>
  <output_dir>out</output_dir>
  <steps>
    <isolate/>
    <antialias><iterations>10</iterations></antialias>
    <distance/>
    <blur><sigma>auto</sigma></blur>
  </steps>
</groom>)");
  ASSERT_TRUE(groom::isNativeGroomFile(dir.file("g.xml")));
  groom::GroomSetup s = groom::loadNativeGroom(dir.file("g.xml"));
  EXPECT_EQ(s.pipeline.stepNames(), (std::vector<std::string>{"binarize", "isolate", "antialias", "distance", "blur"}));
  ASSERT_EQ(s.job.inputs.size(), 3u);
  EXPECT_EQ(s.job.inputs[2], dir.file("segs/s2.nrrd"));
  EXPECT_EQ(s.job.outputs[0], dir.file("out/s0_DT.nrrd"));
  EXPECT_EQ(s.job.reportPath, dir.file("out/groom_report.csv"));
  const auto result = s.pipeline.run(s.job);
  EXPECT_EQ(result.failed(), 0u);
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/s1_DT.transform.txt")));
}

TEST(GroomConfig, NativeErrorsNameFileAndLine) {
  TempDir dir("native-bad");
  writeSegs(dir, 1);
  const std::string f = dir.file("g.xml");
  writeText(f, "<groom>\n<input_dir>segs</input_dir>\n<steps>\n<isolate/>\n<smooth/>\n</steps>\n</groom>\n");
  EXPECT_EQ(parseErrorOf([&] { groom::loadNativeGroom(f); }),
            f + ":5: unknown groom step <smooth> (steps: binarize isolate fill_holes resample pad center crop reflect "
                "antialias distance blur align surface)");
  writeText(f, "<groom>\n<input_dir>segs</input_dir>\n<steps>\n<antialias>\n<iteration>3</iteration>\n</antialias>\n</steps>\n</groom>\n");
  EXPECT_EQ(parseErrorOf([&] { groom::loadNativeGroom(f); }),
            f + ":5: step <antialias>: unknown parameter 'iteration' (did you mean 'iterations'?)");
  writeText(f, "<groom>\n<input_dir>segs</input_dir>\n<steps>\n<distance/>\n<blur><sigma>wide</sigma></blur>\n</steps>\n</groom>\n");
  EXPECT_EQ(parseErrorOf([&] { groom::loadNativeGroom(f); }),
            f + ":5: step <blur>: <sigma> must be 'auto' or a positive number, got 'wide'");
  writeText(f, "<groom>\n<inputs>segs/s0.nrrd</inputs>\n<outputs>a.nrrd b.nrrd</outputs>\n<steps><isolate/></steps>\n</groom>\n");
  EXPECT_EQ(parseErrorOf([&] { groom::loadNativeGroom(f); }), f + ":3: <inputs> has 1 files but <outputs> has 2");
  writeText(f, "<groom>\n<input_dir>segs</input_dir>\n<steps>\n<antialias/>\n<isolate/>\n</steps>\n</groom>\n");
  EXPECT_EQ(parseErrorOf([&] { groom::loadNativeGroom(f); }),
            f + ":3: groom step 3 'isolate' cannot take a level set (made by step 'antialias')");
}

TEST(GroomConfig, V14FileMapsToolsAndTags) {
  TempDir dir("v14");
  writeSegs(dir, 2);
  const std::string f = dir.file("x.groom.xml");
  writeText(f, R"(<?xml version="1.0" encoding="UTF-8"?>
<background>0.0</background>
<foreground>1.0</foreground>
<pad>3</pad>
<transform_file>x.transform</transform_file>
<antialias_iterations>20</antialias_iterations>
<blur_sigma>1.5</blur_sigma>
<icp_iterations>7</icp_iterations>
<inputs>segs/s0.nrrd segs/s1.nrrd</inputs>
<outputs>s0_DT.nrrd s1_DT.nrrd</outputs>
)");
  ScopedLogCapture log(LogLevel::Warning);
  groom::GroomSetup s =
      groom::loadV14Groom(f, {"isolate", "hole_fill", "center", "auto_crop", "antialias", "fastmarching", "blur"});
  EXPECT_NE(log.text().find("icp_iterations"), std::string::npos) << log.text();
  EXPECT_EQ(s.pipeline.stepNames(), (std::vector<std::string>{"binarize", "isolate", "fill_holes", "center", "crop",
                                                              "antialias", "distance", "blur"}));
  EXPECT_EQ(s.job.cohortTransformFile, dir.file("x.transform"));
  EXPECT_EQ(s.job.outputs[1], dir.file("s1_DT.nrrd"));
  EXPECT_THROW(groom::loadV14Groom(f, {"isolate", "align_principal"}), InvalidArgument);
  EXPECT_THROW(groom::loadV14Groom(f, {}), InvalidArgument);
  writeText(f, "<inputs>segs/s0.nrrd</inputs>\n<outputs>a.nrrd</outputs>\n");
  EXPECT_EQ(parseErrorOf([&] { groom::loadV14Groom(f, {"center"}); }),
            f + ": tool 'center' needs <transform_file> (as in the reference system)");
}
