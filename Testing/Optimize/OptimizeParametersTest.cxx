// The "optimize" table: the reference files parse unchanged, defaults are the v5.2 reader's,
// list-length and value errors name file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pssm/Common/Logger.h"
#include "pssm/Optimize/OptimizeParameters.h"

using namespace pssm;
namespace fs = std::filesystem;

namespace {
const ParseOptions kNoFiles{false};

Parameters parse(const std::string& body) {
  return parseParameterText("<?xml version=\"1.0\" ?>\n" + body, "/tmp/p.xml", optimizeParameterTable(), kNoFiles);
}

std::string errorOf(const std::string& body) {
  try {
    parse(body);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}
const std::string kMin = "<number_of_particles>32</number_of_particles>\n<inputs>a.nrrd b.nrrd</inputs>\n";
}  // namespace

TEST(OptimizeParameters, ReferenceDefaultsV52) {
  const Parameters p = parse(kMin);
  const OptimizeSettings s = optimizeSettingsFrom(p);
  EXPECT_EQ(s.processingMode, 3);
  EXPECT_EQ(s.optimizationIterations, 2000);
  EXPECT_EQ(s.iterationsPerSplit, 1000);
  EXPECT_EQ(s.procrustesInterval, 3);
  EXPECT_TRUE(s.procrustesScaling);
  EXPECT_DOUBLE_EQ(s.relativeWeighting, 1.0);
  EXPECT_DOUBLE_EQ(s.initialRelativeWeighting, 0.05);
  EXPECT_DOUBLE_EQ(s.startingRegularization, 1000.0);
  EXPECT_DOUBLE_EQ(s.endingRegularization, 1.0);
  EXPECT_EQ(s.recomputeRegularizationInterval, 1);
  EXPECT_TRUE(s.saveInitSplits);
  EXPECT_EQ(s.checkpointingInterval, 50);
  EXPECT_DOUBLE_EQ(s.initCriterion, 1e-6);
  EXPECT_DOUBLE_EQ(s.optCriterion, 1e-6);
  EXPECT_EQ(s.outputTransformFile, "transform");
  EXPECT_EQ(s.numberOfShapes(), 2);
  EXPECT_EQ(s.outputDir, "/tmp");
}

TEST(OptimizeParameters, ReferenceSphereXmlParsesUnchanged) {
  const std::string xml = std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks/sphere/sphere.xml";
  ScopedLogCapture capture(LogLevel::Warning);
  const Parameters p = parseParameterFile(xml, optimizeParameterTable(), kNoFiles);
  const OptimizeSettings s = optimizeSettingsFrom(p);
  EXPECT_EQ(s.numberOfParticles, std::vector<int>{32});
  EXPECT_DOUBLE_EQ(s.endingRegularization, 10.0);
  EXPECT_EQ(s.procrustesInterval, 1);
  EXPECT_EQ(s.inputs.size(), 4u);
  EXPECT_EQ(fs::path(s.inputs[0]).filename(), "sphere10_DT.nrrd");
  EXPECT_NE(capture.text().find("<verbosity>"), std::string::npos);  // accepted, not acted on: warns
}

TEST(OptimizeParameters, ReferenceConstraintXmlsParse) {
  for (const char* f : {"cutting_plane_multi/cutting_plane.xml", "sphere_constraint/sphere_constraint.xml",
                        "fixed_domain/fixed_domain.xml", "use_normals/use_normals.xml"}) {
    const std::string xml = std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks/xml/" + f;
    ScopedLogCapture capture(LogLevel::Warning);
    const Parameters p = parseParameterFile(xml, optimizeParameterTable(), kNoFiles);
    const OptimizeSettings s = optimizeSettingsFrom(p);
    EXPECT_EQ(s.planes.size(), s.inputs.size()) << f;
  }
}

TEST(OptimizeParameters, CuttingPlanesAndSpheresAreResolved) {
  const Parameters p = parse(kMin +
                             "<num_planes_per_input>1 0</num_planes_per_input>\n"
                             "<cutting_planes>10 10 0 -10 -10 0 10 -10 0</cutting_planes>\n"
                             "<spheres_per_domain>0 1</spheres_per_domain><sphere_radii>-5</sphere_radii>\n"
                             "<sphere_centers>1 2 3</sphere_centers>\n");
  const OptimizeSettings s = optimizeSettingsFrom(p);
  ASSERT_EQ(s.planes[0].size(), 1u);
  EXPECT_TRUE(s.planes[1].empty());
  // (b - a) x (c - a) = (-20,-20,0) x (0,-20,0) = (0, 0, 400): +z side kept
  EXPECT_NEAR((s.planes[0][0].normal - Vector3(0, 0, 1)).norm(), 0.0, 1e-15);
  ASSERT_EQ(s.spheres[1].size(), 1u);
  EXPECT_DOUBLE_EQ(s.spheres[1][0].radius, -5.0);
  EXPECT_EQ(s.spheres[1][0].center, Vector3(1, 2, 3));
}

TEST(OptimizeParameters, ListLengthErrorsNameFileAndLine) {
  EXPECT_NE(errorOf("<domains_per_shape>2</domains_per_shape>\n" + kMin)
                .find("/tmp/p.xml:3: <number_of_particles> has 1 entries but <domains_per_shape> is 2"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<num_planes_per_input>1 1</num_planes_per_input>\n<cutting_planes>1 2 3</cutting_planes>")
                .find("<cutting_planes> has 3 numbers; 9 per plane are needed (18)"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<point_files>a.particles</point_files>").find("<point_files> has 1 files but <inputs> has 2"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<fixed_domains>5</fixed_domains><point_files>a b</point_files>")
                .find("<fixed_domains>: domain 5 does not exist (2 inputs)"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<spheres_per_domain>1 0</spheres_per_domain><sphere_radii>1</sphere_radii>")
                .find("<sphere_centers> has 0 numbers; 3 per sphere are needed (3)"),
            std::string::npos);
}

TEST(OptimizeParameters, UnsupportedValuesAreErrors) {
  EXPECT_NE(errorOf(kMin + "<pairwise_potential_type>1</pairwise_potential_type>").find("not implemented"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<domain_type>mesh</domain_type>").find("<domain_type> 'mesh' is not implemented"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<optimization_iterations>1.5</optimization_iterations>").find("/tmp/p.xml:4"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<starting_regularisation>3</starting_regularisation>")
                .find("did you mean <starting_regularization>"),
            std::string::npos);
  EXPECT_NE(errorOf("<inputs>a.nrrd</inputs>").find("missing required tag <number_of_particles>"), std::string::npos);
}

TEST(OptimizeParameters, MissingInputFilesAreReported) {
  try {
    parseParameterText(kMin, "/nonexistent-dir/p.xml", optimizeParameterTable());
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("input file '/nonexistent-dir/a.nrrd' does not exist"), std::string::npos);
  }
}

TEST(OptimizeParameters, V14AndV6TagsAreAccepted) {
  ScopedLogCapture capture(LogLevel::Warning);
  const Parameters p = parse(kMin + "<output_points_prefix>out/pts</output_points_prefix>\n"
                                    "<narrow_band>4</narrow_band><use_shape_statistics_after>32</use_shape_statistics_after>\n"
                                    "<procrustes_rotation_translation>0</procrustes_rotation_translation>");
  const OptimizeSettings s = optimizeSettingsFrom(p);
  EXPECT_EQ(s.outputPointsPrefix, "out/pts");
  EXPECT_FALSE(s.procrustesRotationTranslation);
  EXPECT_NE(capture.text().find("<narrow_band>"), std::string::npos);
}
