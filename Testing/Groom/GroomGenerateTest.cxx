// pssm-generate -> pssm-groom end to end: the README's default ellipsoid cohort and the
// dissertation's two-slot coffee beans. Interior volume of every distance transform within 2% of
// its segmentation; blur auto keeps every bean one piece without holes.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "GroomTestSupport.h"
#include "pssm/Groom/Outline.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Common/Logger.h"
#include "pssm/Groom/GroomConfig.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/Image/Binary.h"
#include "pssm/Image/Geometry.h"

using namespace pssm;
using namespace pssm::test;

namespace {
void generate(const TempDir& dir, const std::string& xml, const std::string& extra) {
  const std::string cmd = "'" + std::string(PSSM_TOOL_DIR) + "/pssm-generate' -q '" + xml + "' --output-dir '" +
                          dir.file("cohort") + "' " + extra;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

groom::GroomResult groomFolder(const TempDir& dir, const std::string& steps) {
  std::ofstream(dir.file("groom.xml")) << "<groom>\n<input_dir>cohort</input_dir>\n<output_dir>groomed</output_dir>\n<steps>\n"
                                       << steps << "\n</steps>\n</groom>\n";
  groom::GroomSetup s = groom::loadNativeGroom(dir.file("groom.xml"));
  return s.pipeline.run(s.job);
}
/// The README's pipeline: every step but resample and reflect.
const char* const kFullSteps = "<isolate/><fill_holes/><center/><crop><pad>5</pad></crop><antialias/><distance/><align/>"
                               "<blur><sigma>auto</sigma></blur><surface/>";
}  // namespace

TEST(GroomGenerate, DefaultEllipsoidCohortEndToEnd) {
  TempDir dir("gen-ellipsoids");
  generate(dir, std::string(PSSM_SOURCE_DIR) + "/Examples/default/generate.xml", "");
  const auto result = groomFolder(dir, kFullSteps);
  ASSERT_EQ(result.subjects.size(), 12u);
  ASSERT_EQ(result.failed(), 0u);
  ImageGrid<3> first;
  double worst = 0;
  for (std::size_t i = 0; i < result.subjects.size(); ++i) {
    const auto& r = result.subjects[i];
    const auto g = gridOf<3>(readImage<3>(r.output).GetPointer());
    if (i == 0) first = g;
    EXPECT_TRUE(g == first) << r.name;
    worst = std::max(worst, std::abs(r.outputVolume / r.inputVolume - 1));
    EXPECT_TRUE(std::filesystem::exists(r.meshPath));
  }
  EXPECT_LE(worst, 0.02);
  std::cout << "default cohort: worst |DT interior volume / segmentation volume - 1| = " << worst << "\n";
}

TEST(GroomGenerate, TwoSlotCoffeeBeansStayOnePieceWithAutoBlur) {
  TempDir dir("gen-beans");
  generate(dir, std::string(PSSM_SOURCE_DIR) + "/Testing/Generate/data/dissertation/coffee_beans_two_slots.xml",
           "--count 4");
  ScopedLogCapture log(LogLevel::Info);
  const auto result = groomFolder(dir, "<isolate/><fill_holes/><antialias/><distance/><blur><sigma>auto</sigma></blur><surface/>");
  ASSERT_EQ(result.failed(), 0u);
  ASSERT_EQ(result.subjects.size(), 4u);
  for (const auto& r : result.subjects) {
    auto dt = readImage<3>(r.output);
    EXPECT_EQ(countComponentsBelow<3>(dt.GetPointer(), 0.0f), 1u) << r.name;
    EXPECT_EQ(eulerCharacteristic(readMesh(r.meshPath)), 2) << r.name;
    EXPECT_NEAR(r.outputVolume / r.inputVolume, 1.0, 0.02) << r.name;
  }
  std::istringstream lines(log.text());
  for (std::string line; std::getline(lines, line);)
    if (line.find("blur auto sigma") != std::string::npos) std::cout << line << "\n";
}

TEST(GroomGenerate, BoxBump2DContoursEndToEnd) {
  TempDir dir("gen-boxbump2d");
  generate(dir, std::string(PSSM_SOURCE_DIR) + "/Testing/Generate/data/dissertation/box_bump_2d.xml", "--count 4");
  const auto result = groomFolder(dir, kFullSteps);
  ASSERT_EQ(result.subjects.size(), 4u);
  ASSERT_EQ(result.failed(), 0u) << result.subjects[0].error;
  std::vector<double> errors;
  for (const auto& r : result.subjects) {
    EXPECT_EQ(r.dimension, 2u);
    EXPECT_NEAR(r.outputVolume / r.inputVolume, 1.0, 0.02) << r.name;
    const groom::Outline o = groom::readOutline(r.meshPath);
    EXPECT_EQ(o.loops.size(), 1u) << r.name;
    EXPECT_GT(groom::enclosedArea(o), 0) << r.name;
    // the generator's ground-truth contour points, mapped into groomed space, lie on the zero level set
    auto dt = readImage<2>(r.output);
    const double h = dt->GetSpacing()[0];
    const Matrix4 back = r.toOriginal.inverse();
    const PointMatrix truth = readParticles(dir.file("cohort/" + r.name + ".particles"), 2);
    for (Eigen::Index i = 0; i < truth.rows(); ++i) {
      const Eigen::Vector4d q = back * Eigen::Vector4d(truth(i, 0), truth(i, 1), 0, 1);
      errors.push_back(std::abs(interpolateAt<2>(dt.GetPointer(), q.data())) / h);
    }
  }
  std::sort(errors.begin(), errors.end());
  double mean = 0;
  for (double e : errors) mean += e / double(errors.size());
  const double p90 = errors[errors.size() * 9 / 10], worst = errors.back();
  std::cout << "box_bump_2d: |DT| at the ground-truth contour points: mean " << mean << ", 90th percentile " << p90
            << ", max " << worst << " pixels over " << errors.size() << " points\n";
  EXPECT_LT(mean, 0.2);
  EXPECT_LT(p90, 0.5);
  EXPECT_LT(worst, 1.5);  // the box's right-angle corners, rounded by antialias and blur
}
