#include <fstream>
#include <set>

#include "GroomTestSupport.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Threads.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Image/Binary.h"
#include "pssm/Image/Geometry.h"

using namespace pssm;
using namespace pssm::test;
using pssm::groom::GroomJob;
using pssm::groom::Pipeline;

namespace {
struct Subject {
  GridSpec grid;
  Implicit shape;
};

GroomJob writeCohort(const TempDir& dir, const std::vector<Subject>& subjects) {
  return writeCohortOf(dir, subjects, [](const std::string& path, const Subject& s) {
    writeImage<3>(path, voxelize(s.grid, s.shape).GetPointer());
  });
}

Pipeline standardPipeline(const std::string& blurSigma = "") {
  Pipeline p;
  p.add(step("isolate"));
  p.add(step("fill_holes"));
  p.add(step("resample", {{"spacing", "1"}}));
  p.add(step("center"));
  p.add(step("crop", {{"pad", "4"}}));
  p.add(step("antialias"));
  p.add(step("distance"));
  if (!blurSigma.empty()) p.add(step("blur", {{"sigma", blurSigma}}));
  return p;
}

GridSpec grid(std::initializer_list<double> origin, std::initializer_list<double> spacing,
              std::initializer_list<unsigned> size, double rotation = 0) {
  GridSpec g;
  std::copy(origin.begin(), origin.end(), g.origin);
  std::copy(spacing.begin(), spacing.end(), g.spacing);
  std::copy(size.begin(), size.end(), g.size);
  g.rotationZDegrees = rotation;
  return g;
}
}  // namespace

TEST(GroomPipeline, InsertsBinarizeAndRejectsStepsInTheWrongOrder) {
  Pipeline p;
  p.add(step("antialias"));
  p.add(step("isolate"));
  EXPECT_EQ(p.stepNames(), (std::vector<std::string>{"binarize", "antialias", "isolate"}));
  try {
    p.check();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "groom step 3 'isolate' cannot take a level set (made by step 'antialias')");
  }
  Pipeline q;
  q.add(step("distance"));
  q.add(step("surface"));
  q.add(step("blur", {{"sigma", "1"}}));
  EXPECT_THROW(q.check(), InvalidArgument);
}

// Geometry cases: anisotropic spacing, non-zero origin, non-identity direction, all at once.
struct GeometryCase {
  const char* name;
  GridSpec grid;
};
class GroomGeometry : public ::testing::TestWithParam<GeometryCase> {};

TEST_P(GroomGeometry, GroomedSurfaceMapsBackOntoTheOriginalShape) {
  TempDir dir("geometry");
  const GridSpec g = GetParam().grid;
  // centre the ellipsoid in the middle of the (possibly rotated) grid
  auto probe = emptyImage(g);
  FloatImage3::PointType c;
  itk::ContinuousIndex<double, 3> mid;
  for (unsigned d = 0; d < 3; ++d) mid[d] = 0.5 * (g.size[d] - 1);
  probe->TransformContinuousIndexToPhysicalPoint(mid, c);
  const Implicit shape = ellipsoid(c[0] + 0.3, c[1] - 0.2, c[2] + 0.1, 9, 6.5, 7.5);
  const GridSpec second = grid({-3, 2, 1}, {1, 1, 1}, {40, 36, 36});
  const Implicit shape2 = ellipsoid(17, 20, 19, 10, 7, 6);
  GroomJob job = writeCohort(dir, {{g, shape}, {second, shape2}});
  Pipeline p = standardPipeline();
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& r = result.subjects[i];
    auto dt = readImage<3>(r.output);
    const Matrix4 T = readTransformText(r.transformPath);
    EXPECT_TRUE(T.isApprox(r.toOriginal, 1e-12));
    // within ~half of the coarsest input spacing of the analytic surface, in the input's physical space
    const double coarse = i == 0 ? std::max({g.spacing[0], g.spacing[1], g.spacing[2]}) : 1.0;
    EXPECT_LT(analyticDeviation(dt.GetPointer(), T, i == 0 ? shape : shape2), 0.5 * coarse + 0.35) << r.name;
    EXPECT_NEAR(r.outputVolume / r.inputVolume, 1.0, 0.02) << r.name;
  }
  // one grid for both
  const auto g0 = gridOf<3>(readImage<3>(result.subjects[0].output).GetPointer());
  const auto g1 = gridOf<3>(readImage<3>(result.subjects[1].output).GetPointer());
  EXPECT_TRUE(g0 == g1);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GroomGeometry,
    ::testing::Values(GeometryCase{"anisotropic", grid({0, 0, 0}, {0.6, 1.0, 1.7}, {50, 36, 22})},
                      GeometryCase{"origin", grid({-103.25, 47.5, 12.125}, {1, 1, 1}, {34, 30, 32})},
                      GeometryCase{"direction", grid({5, -4, 2}, {1, 1, 1}, {34, 32, 32}, 35)},
                      GeometryCase{"combined", grid({-40.3, 11.7, -6.2}, {0.8, 1.1, 1.4}, {42, 30, 26}, -50)}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(GroomPipeline, CroppedCohortSharesOneGridAndKeepsVolume) {
  TempDir dir("crop");
  std::vector<Subject> subjects = {
      {grid({0, 0, 0}, {1, 1, 1}, {30, 30, 30}), ellipsoid(12, 15, 14, 8, 6, 5)},
      {grid({-10, 5, 3}, {1, 1, 1}, {44, 28, 30}), ellipsoid(10, 19, 18, 11, 6, 7)},
      {grid({7, 7, 7}, {1, 1, 1}, {26, 26, 40}), sphere(20, 20, 27, 7)},
  };
  GroomJob job = writeCohort(dir, subjects);
  Pipeline p = standardPipeline("auto");
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  ImageGrid<3> first;
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    const auto& r = result.subjects[i];
    const auto g = gridOf<3>(readImage<3>(r.output).GetPointer());
    if (i == 0) first = g;
    EXPECT_TRUE(g == first) << r.name;
    EXPECT_NEAR(r.outputVolume / r.inputVolume, 1.0, 0.02) << r.name;
    auto dt = readImage<3>(r.output);
    EXPECT_LT(analyticDeviation(dt.GetPointer(), r.toOriginal, subjects[i].shape), 0.85) << r.name;
  }
  // the report has a header and one row per subject, each with 25 fields
  std::ifstream in(job.reportPath);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 24) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
}

TEST(GroomBlur, AutoSigmaKeepsTheTwoSlotBeanInOnePieceWithoutHoles) {
  TempDir dir("bean");
  // floors about 3 voxels thick under slots 8 wide (the dissertation's mean slot width)
  const Implicit bean = twoSlotBean(30, 14, 12, 4, 8, 4);
  GroomJob job = writeCohort(dir, {{grid({-32, -18, -16}, {1, 1, 1}, {65, 37, 33}), bean}});
  auto runWith = [&](const std::string& sigma, const std::string& preserve = "true", const std::string& maxShift = "0.45") {
    Pipeline p;
    p.add(step("antialias"));
    p.add(step("distance"));
    p.add(step("blur", {{"sigma", sigma}, {"preserve_volume", preserve}, {"max_shift_voxels", maxShift}}));
    p.add(step("surface"));
    const auto result = p.run(job);
    EXPECT_EQ(result.failed(), 0u);
    auto dt = readImage<3>(result.subjects[0].output);
    const TriangleMesh mesh = readMesh(result.subjects[0].meshPath);
    auto outside = binaryToLevelSet<3>(thresholdAbove<3>(dt.GetPointer(), 0.0f).GetPointer());
    return std::make_tuple(countComponentsBelow<3>(dt.GetPointer(), 0.0f), eulerCharacteristic(mesh),
                           countComponentsBelow<3>(outside.GetPointer(), 0.0f));
  };
  const auto [inside, euler, outside] = runWith("auto");
  EXPECT_EQ(inside, 1u);
  EXPECT_EQ(euler, 2);  // one closed genus-0 surface: no holes, no tunnels
  EXPECT_EQ(outside, 1u);
  // the control: a fixed sigma of 3 voxels (plain blur, as the reference system does it) dissolves
  // the thin floors under the slots
  const auto [insideBig, eulerBig, outsideBig] = runWith("3", "false", "0");
  EXPECT_TRUE(insideBig != 1u || eulerBig != 2) << insideBig << " " << eulerBig << " " << outsideBig;
  (void)outsideBig;
}

TEST(GroomReflect, MirroredSubjectMapsBackOntoItsOriginal) {
  TempDir dir("reflect");
  const Implicit snowman = [](double x, double y, double z) {
    return std::min(sphere(14, 15, 15, 7)(x, y, z), sphere(22, 15, 15, 4)(x, y, z));
  };
  GroomJob job = writeCohort(dir, {{grid({0, 0, 0}, {1, 1, 1}, {34, 30, 30}), snowman}});
  Pipeline p;
  p.add(step("center"));
  p.add(step("reflect", {{"axis", "X"}, {"subjects", "seg0"}}));
  p.add(step("antialias"));
  p.add(step("distance"));
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  const Matrix4 T = result.subjects[0].toOriginal;
  const Matrix3 A = T.block<3, 3>(0, 0);
  EXPECT_LT(A.determinant(), 0);
  auto dt = readImage<3>(result.subjects[0].output);
  EXPECT_LT(analyticDeviation(dt.GetPointer(), T, snowman), 0.75);
  // the same subject chosen through a table file gives the same transform
  std::ofstream(dir.file("sides.csv")) << "subject,reflect\n# left ones\nseg0, 1\n";
  Pipeline fromTable;
  fromTable.add(step("center"));
  fromTable.add(step("reflect", {{"subjects_file", dir.file("sides.csv")}}));
  fromTable.add(step("antialias"));
  fromTable.add(step("distance"));
  EXPECT_TRUE(fromTable.run(job).subjects[0].toOriginal.isApprox(T, 1e-12));
  std::ofstream(dir.file("bad.csv")) << "subject,reflect\nseg0,yes\n";
  try {
    step("reflect", {{"subjects_file", dir.file("bad.csv")}});
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.issues().front().format(), dir.file("bad.csv") + ":2: reflect flag must be 0 or 1, got 'yes'");
  }
  // a name that is not in the cohort is an error before any work
  Pipeline wrong;
  wrong.add(step("reflect", {{"subjects", "seg9"}}));
  try {
    wrong.run(job);
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "reflect: subject 'seg9' is not in the cohort");
  }
  // the small sphere, on +x in the input, is on -x after reflection about the centred origin
  const double probe[3] = {-(22 - 15.0), 0, 0};  // centre of mass is near x = 15
  EXPECT_LT(interpolateAt<3>(dt.GetPointer(), probe), 0);
}

TEST(GroomAlign, RigidIcpBringsARotatedCopyOntoTheReference) {
  TempDir dir("align");
  const Implicit a = ellipsoid(20, 20, 18, 12, 7, 5);
  const double ang = 25 * M_PI / 180;
  const Implicit b = [=](double x, double y, double z) {  // a rotated about z through (21, 19, 18), shifted
    const double u = x - 23, v = y - 17;
    return a(21 + std::cos(ang) * u + std::sin(ang) * v, 19 - std::sin(ang) * u + std::cos(ang) * v, z);
  };
  GroomJob job = writeCohort(dir, {{grid({0, 0, 0}, {1, 1, 1}, {42, 40, 36}), a}, {grid({0, 0, 0}, {1, 1, 1}, {42, 40, 36}), b}});
  Pipeline p;
  p.add(step("center"));
  p.add(step("pad", {{"voxels", "4"}}));
  p.add(step("antialias"));
  p.add(step("distance"));
  p.add(step("align", {{"reference", "seg0"}}));
  p.add(step("surface"));
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  const TriangleMesh ma = readMesh(result.subjects[0].meshPath), mb = readMesh(result.subjects[1].meshPath);
  EXPECT_LT(groom::centredChamferDistance(ma, mb), 0.35);
  for (int s = 0; s < 2; ++s) {
    auto dt = readImage<3>(result.subjects[s].output);
    EXPECT_LT(analyticDeviation(dt.GetPointer(), result.subjects[s].toOriginal, s == 0 ? a : b), 0.8) << s;
  }
  // the recovered rotation is the planted one
  const Matrix4 R = result.subjects[1].toOriginal;
  EXPECT_NEAR(std::abs(std::atan2(R(1, 0), R(0, 0))), ang, 0.03);
}

TEST(GroomPipeline, ResultsDoNotDependOnTheThreadCount) {
  TempDir dir("threads");
  std::vector<Subject> subjects = {
      {grid({0, 0, 0}, {1, 1, 1}, {28, 28, 28}), ellipsoid(13, 14, 14, 8, 6, 5)},
      {grid({2, 0, 0}, {1, 1, 1}, {30, 28, 28}), ellipsoid(16, 14, 13, 9, 5, 6)},
      {grid({0, 1, 0}, {1, 1, 1}, {28, 30, 28}), sphere(14, 15, 14, 7)},
  };
  GroomJob job = writeCohort(dir, subjects);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::vector<std::string> first;
  for (int threads : {1, 3}) {
    setThreadCount(threads);
    Pipeline p = standardPipeline("auto");
    p.run(job);
    for (std::size_t i = 0; i < subjects.size(); ++i) {
      if (threads == 1) first.push_back(bytes(job.outputs[i]));
      else EXPECT_EQ(bytes(job.outputs[i]), first[i]) << i;
    }
  }
  setThreadCount(0);
}

// ---- bad input ------------------------------------------------------------------------------------
class GroomBadInput : public ::testing::Test {
protected:
  TempDir dir{"bad"};
  GroomJob job;
  void SetUp() override {
    job = writeCohort(dir, {{grid({0, 0, 0}, {1, 1, 1}, {20, 20, 20}), sphere(10, 10, 10, 5)},
                            {grid({0, 0, 0}, {1, 1, 1}, {20, 20, 20}), sphere(9, 10, 11, 6)}});
  }
  /// Runs a small pipeline and returns the error message; checks that nothing new was written.
  std::string failure() {
    Pipeline p;
    p.add(step("center"));
    p.add(step("crop", {{"pad", "2"}}));
    p.add(step("antialias"));
    p.add(step("distance"));
    return failureOf(p, job, dir);
  }
  void replace(const std::string& path, FloatImage3::Pointer img) { writeImage<3>(path, img.GetPointer()); }
};

TEST_F(GroomBadInput, UnreadableFileNamesTheSubject) {
  std::ofstream(job.inputs[1], std::ios::trunc) << "not an image";
  EXPECT_NE(failure().find("subject seg1 (" + job.inputs[1] + "):"), std::string::npos);
}

TEST_F(GroomBadInput, EmptySegmentation) {
  replace(job.inputs[0], emptyImage(grid({0, 0, 0}, {1, 1, 1}, {20, 20, 20})));
  const std::string m = failure();
  EXPECT_NE(m.find("subject seg0"), std::string::npos);
  EXPECT_NE(m.find("empty segmentation: every voxel is background (0)"), std::string::npos) << m;
}

TEST_F(GroomBadInput, SeveralLabelsWithoutAChoice) {
  auto img = voxelize(grid({0, 0, 0}, {1, 1, 1}, {20, 20, 20}), sphere(10, 10, 10, 5), 1.0f);
  auto two = voxelize(grid({0, 0, 0}, {1, 1, 1}, {20, 20, 20}), sphere(10, 10, 10, 2), 2.0f);
  for (std::size_t i = 0; i < 8000; ++i)
    if (two->GetBufferPointer()[i] != 0) img->GetBufferPointer()[i] = 2.0f;
  replace(job.inputs[1], img);
  const std::string m = failure();
  EXPECT_NE(m.find("subject seg1"), std::string::npos);
  EXPECT_NE(m.find("several labels (1, 2) and no label chosen"), std::string::npos) << m;
}

TEST_F(GroomBadInput, TwoDimensionalImageInA3DCohort) {
  auto img = FloatImage2::New();
  FloatImage2::RegionType region;
  region.SetSize(0, 10);
  region.SetSize(1, 10);
  img->SetRegions(region);
  img->Allocate();
  img->FillBuffer(1.0f);
  writeImage<2>(job.inputs[0], img.GetPointer());
  const std::string m = failure();
  EXPECT_NE(m.find("subject seg0"), std::string::npos);
  EXPECT_NE(m.find("image is 2D but this cohort is groomed in 3D"), std::string::npos) << m;
}

TEST_F(GroomBadInput, NaNVoxel) {
  auto img = voxelize(grid({0, 0, 0}, {1, 1, 1}, {20, 20, 20}), sphere(10, 10, 10, 5));
  img->GetBufferPointer()[37] = std::numeric_limits<float>::quiet_NaN();
  replace(job.inputs[1], img);
  const std::string m = failure();
  EXPECT_NE(m.find("subject seg1"), std::string::npos);
  EXPECT_NE(m.find("non-finite voxel value"), std::string::npos) << m;
}

TEST_F(GroomBadInput, ListsOfDifferentLength) {
  job.outputs.pop_back();
  EXPECT_NE(failure().find("2 inputs but 1 outputs"), std::string::npos);
}

TEST_F(GroomBadInput, OutputOverwritingAnInput) {
  job.outputs[0] = job.inputs[1];
  const std::string m = failure();
  EXPECT_NE(m.find("would overwrite input"), std::string::npos) << m;
}

TEST_F(GroomBadInput, KeepGoingGroomsTheOthersAndReportsTheFailure) {
  replace(job.inputs[0], emptyImage(grid({0, 0, 0}, {1, 1, 1}, {20, 20, 20})));
  job.keepGoing = true;
  Pipeline p;
  p.add(step("center"));
  p.add(step("crop"));
  p.add(step("antialias"));
  p.add(step("distance"));
  const auto result = p.run(job);
  EXPECT_EQ(result.failed(), 1u);
  EXPECT_FALSE(result.subjects[0].ok);
  EXPECT_TRUE(result.subjects[1].ok);
  EXPECT_FALSE(std::filesystem::exists(job.outputs[0]));
  EXPECT_TRUE(std::filesystem::exists(job.outputs[1]));
  std::ifstream in(job.reportPath);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(all.find("seg0," + job.inputs[0] + "," + job.outputs[0] + ",failed,"), std::string::npos) << all;
}

TEST(GroomSurface, SmoothedDecimatedMeshIsClosedOutwardAndNearTheTargetSize) {
  TempDir dir("surface");
  const Implicit shape = ellipsoid(15, 16, 14, 10, 7, 6);
  GroomJob job = writeCohort(dir, {{grid({0, 0, 0}, {1, 1, 1}, {32, 32, 30}), shape}});
  Pipeline p;
  p.add(step("antialias"));
  p.add(step("distance"));
  p.add(step("surface", {{"smoothing_iterations", "15"}, {"target_vertices", "600"}, {"format", "ply"}}));
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  EXPECT_EQ(result.subjects[0].meshPath, dir.file("out/seg0_DT.ply"));
  const TriangleMesh m = readMesh(result.subjects[0].meshPath);
  EXPECT_NEAR(m.numVertices(), 600, 60);
  EXPECT_EQ(eulerCharacteristic(m), 2);
  const double v = groom::enclosedVolume(m);  // positive: faces point outward
  EXPECT_NEAR(v / (4.0 / 3 * M_PI * 10 * 7 * 6), 1.0, 0.05);
  for (int i = 0; i < m.numVertices(); ++i) EXPECT_LT(std::abs(shape(m.V(i, 0), m.V(i, 1), m.V(i, 2))), 0.9) << i;
}
