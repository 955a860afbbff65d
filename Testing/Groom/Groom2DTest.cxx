// Grooming 2D images: every step with a 2D meaning on analytic discs and ellipses, the outline
// output, and the steps (or options) that refuse 2D.
#include <fstream>
#include <sstream>

#include "GroomTest2DSupport.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Threads.h"
#include "pssm/Groom/GroomConfig.h"
#include "pssm/Groom/Outline.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Image/Binary.h"
#include "pssm/Image/Geometry.h"

using namespace pssm;
using namespace pssm::test;
using pssm::groom::GroomJob;
using pssm::groom::Outline;
using pssm::groom::Pipeline;

namespace {
Pipeline pipeline(const std::vector<std::pair<std::string, std::map<std::string, std::string>>>& steps) {
  Pipeline p;
  for (const auto& [name, values] : steps) p.add(step(name, values));
  return p;
}

std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool hasWarning(const groom::SubjectResult& r, const std::string& w) {
  return std::find(r.warnings.begin(), r.warnings.end(), w) != r.warnings.end();
}
}  // namespace

TEST(GroomOutline, MarchingSquaresOnADiscIsOneClosedCounterClockwiseLoop) {
  // exact distance of a disc of radius 12.5 centred off the lattice
  const Shape2 f = disc(20.3, 19.6, 12.5);
  const Grid2 g = grid2(0, 0, 40, 40);
  auto img = zeroImage<2>(g.origin, g.spacing, g.size, 0);
  itk::ImageRegionIteratorWithIndex<FloatImage2> it(img, img->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) it.Set(float(f(it.GetIndex()[0], it.GetIndex()[1])));
  const Outline o = groom::extractOutline(img.GetPointer(), 0.0);
  ASSERT_EQ(o.loops.size(), 1u);
  double worst = 0;
  for (int i = 0; i < o.numPoints(); ++i) worst = std::max(worst, std::abs(f(o.V(i, 0), o.V(i, 1))));
  EXPECT_LT(worst, 0.01);  // linear interpolation of an exact distance: chord error only
  EXPECT_NEAR(groom::enclosedArea(o) / (M_PI * 12.5 * 12.5), 1.0, 0.002);
  EXPECT_NEAR(groom::outlineLength(o) / (2 * M_PI * 12.5), 1.0, 0.002);
  // a hole runs the other way: the annulus' area is outer minus inner
  const Shape2 ring = [&](double x, double y) { return std::max(f(x, y), -disc(20.3, 19.6, 5.5)(x, y)); };
  for (it.GoToBegin(); !it.IsAtEnd(); ++it) it.Set(float(ring(it.GetIndex()[0], it.GetIndex()[1])));
  const Outline r = groom::extractOutline(img.GetPointer(), 0.0);
  ASSERT_EQ(r.loops.size(), 2u);
  EXPECT_NEAR(groom::enclosedArea(r) / (M_PI * (12.5 * 12.5 - 5.5 * 5.5)), 1.0, 0.005);
  // a mirrored direction keeps the interior on the left
  FloatImage2::DirectionType flip;
  flip.SetIdentity();
  flip(0, 0) = -1;
  img->SetDirection(flip);
  EXPECT_GT(groom::enclosedArea(groom::extractOutline(img.GetPointer(), 0.0)), 0);
  // a shape touching the border is closed half a pixel beyond it
  FloatImage2::DirectionType identity;
  identity.SetIdentity();
  img->SetDirection(identity);
  img->FillBuffer(-1.0f);
  const Outline full = groom::extractOutline(img.GetPointer(), 0.0);
  ASSERT_EQ(full.loops.size(), 1u);
  EXPECT_DOUBLE_EQ(groom::enclosedArea(full), 40.0 * 40.0 - 4 * 0.125);  // marching squares cuts the corners
  img->FillBuffer(1.0f);
  EXPECT_THROW(groom::extractOutline(img.GetPointer(), 0.0), InvalidArgument);
}

TEST(GroomOutline, WrittenPolylineIsClosedOrientedAndTwoPiRLong) {
  TempDir dir("2d-outline");
  const double r = 20;
  const Shape2 shape = disc(30.4, 29.7, r);
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 60, 60), shape}});
  for (const std::string target : {"0", "100"}) {
    Pipeline p = pipeline({{"antialias", {}}, {"distance", {}}, {"surface", {{"target_vertices", target}}}});
    const auto result = p.run(job);
    ASSERT_EQ(result.failed(), 0u) << result.subjects[0].error;
    ASSERT_EQ(result.subjects[0].meshPath, dir.file("out/seg0_DT.vtk"));
    const Outline o = groom::readOutline(result.subjects[0].meshPath);  // throws on an open polyline
    ASSERT_EQ(o.loops.size(), 1u);
    if (target == "100") {
      EXPECT_EQ(o.numPoints(), 100);
    }
    const double lengthError = groom::outlineLength(o) / (2 * M_PI * r) - 1;
    const double areaError = groom::enclosedArea(o) / (M_PI * r * r) - 1;  // positive: counter-clockwise
    double worst = 0;
    for (int i = 0; i < o.numPoints(); ++i) worst = std::max(worst, std::abs(shape(o.V(i, 0), o.V(i, 1))));
    std::cout << "outline (" << o.numPoints() << " points): length error " << lengthError << ", area error "
              << areaError << ", largest distance to the circle " << worst << " px\n";
    EXPECT_LT(std::abs(lengthError), 0.01);
    EXPECT_LT(std::abs(areaError), 0.01);
    EXPECT_LT(worst, 0.35);
  }
  // smoothing: the staircase outline of the binary's distance transform gets shorter (closer to
  // 2 pi r), every point moves (none is held as a line end), and the loop stays closed
  auto outlineOf = [&](const std::string& iterations) {
    Pipeline p = pipeline({{"distance", {}}, {"surface", {{"smoothing_iterations", iterations}, {"format", "vtp"}}}});
    const auto result = p.run(job);
    EXPECT_EQ(result.failed(), 0u) << result.subjects[0].error;
    return groom::readOutline(result.subjects[0].meshPath);
  };
  const Outline rough = outlineOf("0"), smooth = outlineOf("20");
  ASSERT_EQ(smooth.loops.size(), 1u);
  ASSERT_EQ(smooth.numPoints(), rough.numPoints());
  const double roughError = groom::outlineLength(rough) / (2 * M_PI * r) - 1;
  const double smoothError = groom::outlineLength(smooth) / (2 * M_PI * r) - 1;
  const double leastMove = (smooth.V - rough.V).rowwise().norm().minCoeff();
  std::cout << "binary outline length error " << roughError << ", smoothed (20 iterations) " << smoothError
            << "; smallest point move " << leastMove << " px\n";
  EXPECT_LT(std::abs(smoothError), std::abs(roughError) - 0.001);
  EXPECT_GT(leastMove, 0.001);
}

TEST(Groom2D, DiscThroughTheStandardStepsMatchesTheAnalyticCircle) {
  TempDir dir("2d-disc");
  const double r = 15;
  const Shape2 a = disc(24.3, 23.6, r), b = ellipse(-7.2, 40.4, 13, 9);
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 48, 48), a}, {grid2(-27, 26, 54, 28, 0.7, 1.2), b}});
  Pipeline p = pipeline({{"isolate", {}}, {"fill_holes", {}}, {"resample", {{"spacing", "1"}}}, {"center", {}},
                         {"crop", {{"pad", "4"}}}, {"antialias", {}}, {"distance", {}}, {"blur", {{"sigma", "auto"}}}});
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u) << result.subjects[0].error << result.subjects[1].error;
  const auto g0 = gridOf<2>(readImage<2>(result.subjects[0].output).GetPointer());
  const auto g1 = gridOf<2>(readImage<2>(result.subjects[1].output).GetPointer());
  EXPECT_TRUE(g0 == g1);  // crop: one grid for the cohort
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& r2 = result.subjects[i];
    EXPECT_EQ(r2.dimension, 2u);
    auto dt = readImage<2>(r2.output);
    const Matrix4 T = readTransformText(r2.transformPath);
    double mean = 0;
    const double worst = contourDeviation(dt.GetPointer(), T, i == 0 ? a : b, &mean);
    std::cout << r2.name << ": zero contour vs analytic shape: max " << worst << ", mean " << mean
              << " px; area ratio " << r2.outputVolume / r2.inputVolume << "\n";
    EXPECT_LT(worst, i == 0 ? 0.3 : 0.6) << r2.name;  // the ellipse was on 0.7 x 1.2 pixels
    EXPECT_NEAR(r2.outputVolume / r2.inputVolume, 1.0, 0.02) << r2.name;
  }
  // a distance transform: away from the contour the value is the distance to the circle
  auto dt = readImage<2>(result.subjects[0].output);
  const Matrix4 T = result.subjects[0].toOriginal;
  // (near the contour from the sub-pixel crossings; the far field is the distance to the nearest
  // pixel centre outside minus half a pixel, within half a pixel, and the blur may move it 0.45 more)
  for (double rho : {3.0, 8.0, 12.0, 13.5, 15.75}) {  // (the crop box ends 4 pixels outside)
    const double p2[2] = {24.3 - T(0, 3) + rho, 23.6 - T(1, 3)};
    const double value = interpolateAt<2>(dt.GetPointer(), p2);
    std::cout << "distance at " << rho << " from the centre: " << value << " (exact " << rho - r << ")\n";
    EXPECT_NEAR(value, rho - r, std::abs(rho - r) <= 2 ? 0.3 : 0.95) << rho;
  }
  // report: 2D rows leave the z fields empty
  std::ifstream in(job.reportPath);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(row.find(",ok,"), std::string::npos);
  EXPECT_NE(row.find(",1,1,,"), std::string::npos) << row;  // spacing x, y and an empty z
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 24) << row;
}

TEST(Groom2D, IsolateKeepsTheLargestBlob) {
  TempDir dir("2d-isolate");
  // the small blob touches the big one only at a corner: 8-connected in 2D, so it must be apart
  const Shape2 two = unite(disc(15, 20, 9), disc(37, 20, 4));
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 48, 40), two}});
  Pipeline p = pipeline({{"isolate", {}}, {"antialias", {}}, {"distance", {}}});
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  EXPECT_TRUE(hasWarning(result.subjects[0], "isolate: kept the largest of 2 components"));
  auto dt = readImage<2>(result.subjects[0].output);
  EXPECT_EQ(countComponentsBelow<2>(dt.GetPointer(), 0.0f), 1u);
  const double small[2] = {37, 20}, big[2] = {15, 20};
  EXPECT_NEAR(interpolateAt<2>(dt.GetPointer(), small), 37 - 15 - 9, 0.5);  // distance to the big disc
  EXPECT_LT(interpolateAt<2>(dt.GetPointer(), big), -8);
  // without isolate both blobs stay
  Pipeline q = pipeline({{"antialias", {}}, {"distance", {}}});
  auto both = readImage<2>(q.run(job).subjects[0].output);
  EXPECT_EQ(countComponentsBelow<2>(both.GetPointer(), 0.0f), 2u);
}

TEST(Groom2D, FillHolesFillsAnInteriorHoleOnly) {
  TempDir dir("2d-holes");
  const Shape2 outer = disc(20, 20, 12), hole = disc(18, 21, 4);
  const Shape2 ringShape = [=](double x, double y) { return std::max(outer(x, y), -hole(x, y)); };
  // a notch open to the outside is not a hole
  const Shape2 notched = [=](double x, double y) {
    return std::max(ringShape(x, y), -std::max(std::abs(y - 20) - 1.5, 26.0 - x));
  };
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 40, 40), notched}});
  std::size_t holePixels = 0;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y) holePixels += hole(x, y) <= 0 && outer(x, y) < 0;
  Pipeline p = pipeline({{"fill_holes", {}}, {"distance", {}}});
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  EXPECT_TRUE(hasWarning(result.subjects[0], "fill_holes: filled " + std::to_string(holePixels) + " voxels"))
      << (result.subjects[0].warnings.empty() ? "" : result.subjects[0].warnings[0]);
  auto dt = readImage<2>(result.subjects[0].output);
  const double centre[2] = {18, 21}, notch[2] = {30, 20};
  EXPECT_LT(interpolateAt<2>(dt.GetPointer(), centre), -5);
  EXPECT_GT(interpolateAt<2>(dt.GetPointer(), notch), 0);
  EXPECT_NEAR(result.subjects[0].outputVolume, result.subjects[0].inputVolume + double(holePixels), 1.0);
}

TEST(Groom2D, BlurAutoKeepsAThinNeckThatAPlainBlurCuts) {
  TempDir dir("2d-blur");
  // two discs joined by a neck 3 pixels wide
  const Shape2 bell = unite(unite(disc(14, 20, 9), disc(46, 20, 9)), [](double x, double y) {
    return std::max(std::abs(y - 20) - 1.5, std::abs(x - 30) - 12);
  });
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 60, 40), bell}});
  auto run = [&](const std::map<std::string, std::string>& blur) {
    Pipeline p = pipeline({{"antialias", {}}, {"distance", {}}, {"blur", blur}});
    const auto result = p.run(job);
    EXPECT_EQ(result.failed(), 0u);
    auto dt = readImage<2>(result.subjects[0].output);
    return countComponentsBelow<2>(dt.GetPointer(), 0.0f);
  };
  ScopedLogCapture log(LogLevel::Info);
  EXPECT_EQ(run({{"sigma", "auto"}}), 1u);
  // the chosen sigma is half the neck's half width (1.5), found as the feature size
  const std::string text = log.text();
  const auto at = text.find("blur auto sigma ");
  ASSERT_NE(at, std::string::npos) << text;
  const double sigma = std::stod(text.substr(at + 16));
  std::cout << "2D blur auto: " << text.substr(at, text.find('\n', at) - at) << "\n";
  EXPECT_GT(sigma, 0.5);
  EXPECT_LT(sigma, 1.0);
  EXPECT_NE(text.find(", a wall)"), std::string::npos);
  // the reference's plain blur with sigma 3 pixels cuts the neck
  EXPECT_EQ(run({{"sigma", "3"}, {"preserve_volume", "false"}, {"max_shift_voxels", "0"}}), 2u);
}

TEST(Groom2D, CenterMovesTheCentroidToTheOriginAndCropToTheImageCentre) {
  TempDir dir("2d-center");
  const Shape2 shape = ellipse(31.3, 17.8, 11, 6);
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 50, 36), shape}});
  Pipeline exact = pipeline({{"center", {{"snap_to_grid", "false"}}}});
  const auto r1 = exact.run(job).subjects[0];
  auto bin = readImage<2>(r1.output);
  PhysVec<2> c{};
  ASSERT_TRUE(centerOfMassBelow<2>(binaryToLevelSet<2>(bin.GetPointer()).GetPointer(), 0.0f, c));
  EXPECT_NEAR(c[0], 0, 1e-9);
  EXPECT_NEAR(c[1], 0, 1e-9);
  // the moved distance is the shape's centre (its pixels' centroid, within a tenth of a pixel)
  EXPECT_NEAR(r1.toOriginal(0, 3), 31.3, 0.1);
  EXPECT_NEAR(r1.toOriginal(1, 3), 17.8, 0.1);
  EXPECT_EQ(r1.toOriginal(2, 3), 0.0);
  // snapped (default) then cropped: the centroid lies within half a pixel of the origin and, the
  // ellipse being symmetric, within a pixel of the image centre
  Pipeline snapped = pipeline({{"center", {}}, {"crop", {{"pad", "3"}}}, {"antialias", {}}, {"distance", {}}});
  const auto r2 = snapped.run(job).subjects[0];
  auto dt = readImage<2>(r2.output);
  ASSERT_TRUE(centerOfMassBelow<2>(dt.GetPointer(), 0.0f, c));
  EXPECT_LE(std::abs(c[0]), 0.5);
  EXPECT_LE(std::abs(c[1]), 0.5);
  const auto g = gridOf<2>(dt.GetPointer());
  for (unsigned d = 0; d < 2; ++d) EXPECT_LE(std::abs(g.origin[d] + 0.5 * g.spacing[d] * (g.size[d] - 1) - c[d]), 1.0);
  EXPECT_LT(contourDeviation(dt.GetPointer(), r2.toOriginal, shape), 0.5);
}

TEST(Groom2D, AlignRecoversAKnownRotationAndTranslation) {
  TempDir dir("2d-align");
  // an egg: an ellipse with a disc on one end (no mirror symmetry across its long axis' normal)
  const Shape2 a = unite(ellipse(24, 22, 13, 7), disc(33, 22, 6));
  const double ang = 25 * M_PI / 180, tx = 4.5, ty = -3.25;
  const Shape2 b = [=](double x, double y) {  // a rotated by ang about (24, 22), then moved by (tx, ty)
    const double u = x - tx - 24, v = y - ty - 22;
    return a(24 + std::cos(ang) * u + std::sin(ang) * v, 22 - std::sin(ang) * u + std::cos(ang) * v);
  };
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 56, 50), a}, {grid2(0, 0, 56, 50), b}});
  Pipeline p = pipeline({{"pad", {{"voxels", "4"}}}, {"antialias", {}}, {"distance", {}},
                         {"align", {{"reference", "seg0"}}}, {"surface", {}}});
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u) << result.subjects[1].error;
  // the recovered transform maps b's groomed space back onto b: its rotation is the planted one
  const Matrix4 R = result.subjects[1].toOriginal;
  const double recovered = std::atan2(R(1, 0), R(0, 0));
  std::cout << "2D align: planted rotation 25 deg, recovered " << recovered * 180 / M_PI << " deg; translation ("
            << R(0, 3) << ", " << R(1, 3) << ")\n";
  EXPECT_NEAR(recovered, ang, 0.5 * M_PI / 180);
  EXPECT_GT((R.block<2, 2>(0, 0).determinant()), 0);  // never a mirror
  // b's aligned shape lies on a's: x = R^-1 (y) with y on b maps onto a, i.e. R = the planted motion
  const Eigen::Vector4d c = R * Eigen::Vector4d(24, 22, 0, 1);
  EXPECT_NEAR(c[0], 24 + tx, 0.3);
  EXPECT_NEAR(c[1], 22 + ty, 0.3);
  const Outline oa = groom::readOutline(result.subjects[0].meshPath), ob = groom::readOutline(result.subjects[1].meshPath);
  auto planar = [](const Outline& o) {
    TriangleMesh m;
    m.V.setZero(o.numPoints(), 3);
    m.V.leftCols<2>() = o.V;
    return m;
  };
  const double chamfer = groom::centredChamferDistance(planar(oa), planar(ob));
  std::cout << "2D align: centred Chamfer distance between the aligned outlines " << chamfer << " px\n";
  EXPECT_LT(chamfer, 0.3);
  for (int s = 0; s < 2; ++s) {
    auto dt = readImage<2>(result.subjects[s].output);
    EXPECT_LT(contourDeviation(dt.GetPointer(), result.subjects[s].toOriginal, s == 0 ? a : b), 0.6) << s;
  }
  // not applied: the transform is written instead, and it is the inverse of the applied one
  Pipeline q = pipeline({{"pad", {{"voxels", "4"}}}, {"antialias", {}}, {"distance", {}},
                         {"align", {{"reference", "seg0"}, {"apply", "false"}}}});
  const auto written = q.run(job);
  const Matrix4 M = readTransformText(written.subjects[1].alignmentPath);
  EXPECT_TRUE((M * R).isApprox(Matrix4::Identity(), 1e-9));
}

TEST(Groom2D, ReflectAboutYMapsBackOntoTheOriginal) {
  TempDir dir("2d-reflect");
  const Shape2 snowman = unite(disc(14, 15, 7), disc(15, 24, 4));
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 30, 34), snowman}});
  Pipeline p = pipeline({{"center", {}}, {"reflect", {{"axis", "Y"}, {"subjects", "seg0"}}}, {"antialias", {}}, {"distance", {}}});
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  const Matrix4 T = result.subjects[0].toOriginal;
  EXPECT_LT((T.block<2, 2>(0, 0).determinant()), 0);
  EXPECT_EQ(T(2, 2), 1.0);
  auto dt = readImage<2>(result.subjects[0].output);
  EXPECT_LT(contourDeviation(dt.GetPointer(), T, snowman), 0.6);
  // the small disc, on +y in the input, is on -y after the reflection
  const Eigen::Vector4d head = T.inverse() * Eigen::Vector4d(15, 24, 0, 1);
  EXPECT_LT(head[1], -5);
  EXPECT_LT(interpolateAt<2>(dt.GetPointer(), head.data()), 0);
}

TEST(Groom2D, ResampleMakesAnAnisotropicImageIsotropic) {
  TempDir dir("2d-resample");
  const Shape2 shape = ellipse(12.1, 15.3, 8, 11);
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 50, 30, 0.5, 1.0), shape}});
  Pipeline p = pipeline({{"resample", {{"spacing", "0"}}}, {"antialias", {}}, {"distance", {}}});
  const auto result = p.run(job);
  ASSERT_EQ(result.failed(), 0u);
  auto dt = readImage<2>(result.subjects[0].output);
  const auto g = gridOf<2>(dt.GetPointer());
  EXPECT_EQ(g.spacing[0], 0.5);  // the cohort's finest spacing
  EXPECT_EQ(g.spacing[1], 0.5);
  EXPECT_LT(contourDeviation(dt.GetPointer(), result.subjects[0].toOriginal, shape), 0.5 * 1.0 + 0.1);
  EXPECT_NEAR(result.subjects[0].outputVolume / result.subjects[0].inputVolume, 1.0, 0.02);
}

TEST(Groom2D, ResultsDoNotDependOnTheThreadCount) {
  TempDir dir("2d-threads");
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 40, 40), ellipse(20, 19, 12, 8)},
                                    {grid2(2, 0, 40, 40), disc(21, 20, 10)},
                                    {grid2(0, 1, 40, 40), ellipse(19, 21, 9, 13)}});
  std::vector<std::string> first;
  for (int threads : {1, 3}) {
    setThreadCount(threads);
    Pipeline p = pipeline({{"isolate", {}}, {"center", {}}, {"crop", {{"pad", "3"}}}, {"antialias", {}},
                           {"distance", {}}, {"align", {}}, {"blur", {}}, {"surface", {{"target_vertices", "150"}}}});
    const auto result = p.run(job);
    ASSERT_EQ(result.failed(), 0u);
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string all = bytes(job.outputs[i]) + bytes(result.subjects[i].meshPath) + bytes(result.subjects[i].transformPath);
      if (threads == 1) first.push_back(all);
      else EXPECT_EQ(all, first[i]) << i;
    }
  }
  setThreadCount(0);
}

// ---- what refuses 2D, and bad 2D input ----------------------------------------------------------
TEST(Groom2DBadInput, ReflectAboutZIsRefusedNamingTheStepAndTheFile) {
  TempDir dir("2d-bad-z");
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 20, 20), disc(10, 10, 5)}});
  Pipeline p = pipeline({{"center", {}}, {"reflect", {{"axis", "Z"}, {"subjects", "seg0"}}}, {"distance", {}}});
  EXPECT_NE(failureOf(p, job, dir)
                .find("subject seg0 (" + job.inputs[0] +
                      "): groom step 3 'reflect' cannot run on this 2D image: axis Z has no meaning in a 2D image"),
            std::string::npos);
}

TEST(Groom2DBadInput, TriangleMeshFormatsCannotHoldAnOutline) {
  TempDir dir("2d-bad-ply");
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 20, 20), disc(10, 10, 5)}});
  Pipeline p = pipeline({{"distance", {}}, {"surface", {{"format", "ply"}}}});
  EXPECT_NE(failureOf(p, job, dir)
                .find("subject seg0 (" + job.inputs[0] +
                      "): groom step 3 'surface' cannot run on this 2D image: format 'ply' holds triangles only and "
                      "cannot hold a 2D outline (polylines); use vtk or vtp"),
            std::string::npos);
}

TEST(Groom2DBadInput, EmptyImageNamesTheSubjectAndFile) {
  TempDir dir("2d-bad-empty");
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 20, 20), disc(10, 10, 5)}, {grid2(0, 0, 20, 20), disc(10, 10, -1)}});
  Pipeline p = pipeline({{"center", {}}, {"crop", {}}, {"antialias", {}}, {"distance", {}}});
  const std::string m = failureOf(p, job, dir);
  EXPECT_NE(m.find("subject seg1 (" + job.inputs[1] + "): empty segmentation: every voxel is background (0)"),
            std::string::npos)
      << m;
}

TEST(Groom2DBadInput, ThreeDimensionalImageInA2DCohort) {
  TempDir dir("2d-bad-3d");
  GroomJob job = writeCohort2(dir, {{grid2(0, 0, 20, 20), disc(10, 10, 5)}, {grid2(0, 0, 20, 20), disc(10, 10, 6)},
                                    {grid2(0, 0, 20, 20), disc(10, 10, 7)}});
  GridSpec g;
  g.size[0] = g.size[1] = g.size[2] = 12;
  writeImage<3>(job.inputs[1], voxelize(g, sphere(6, 6, 6, 3)).GetPointer());
  Pipeline p = pipeline({{"distance", {}}});
  const std::string m = failureOf(p, job, dir);
  EXPECT_NE(m.find("subject seg1 (" + job.inputs[1] + "): image is 3D but this cohort is groomed in 2D"),
            std::string::npos)
      << m;
  EXPECT_EQ(groom::cohortDimension({2, 3}), 3u);
  EXPECT_EQ(groom::cohortDimension({2, 3, 2}), 2u);
}
