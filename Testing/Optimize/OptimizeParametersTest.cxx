// The "optimize" table: the reference files parse unchanged, defaults are the v5.2 reader's,
// list-length and value errors name file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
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
  EXPECT_EQ(s.schedule.processingMode, 3);
  EXPECT_EQ(s.schedule.optimizationIterations, 2000);
  EXPECT_EQ(s.schedule.iterationsPerSplit, 1000);
  EXPECT_EQ(s.schedule.procrustesInterval, 3);
  EXPECT_TRUE(s.schedule.procrustesScaling);
  EXPECT_DOUBLE_EQ(s.schedule.relativeWeighting, 1.0);
  EXPECT_DOUBLE_EQ(s.schedule.initialRelativeWeighting, 0.05);
  EXPECT_DOUBLE_EQ(s.schedule.startingRegularization, 1000.0);
  EXPECT_DOUBLE_EQ(s.schedule.endingRegularization, 1.0);
  EXPECT_EQ(s.schedule.recomputeRegularizationInterval, 1);
  EXPECT_TRUE(s.saveInitSplits);
  EXPECT_EQ(s.checkpointingInterval, 50);
  EXPECT_DOUBLE_EQ(s.schedule.initCriterion, 1e-6);
  EXPECT_DOUBLE_EQ(s.schedule.optCriterion, 1e-6);
  EXPECT_EQ(s.outputTransformFile, "transform");
  EXPECT_EQ(s.numberOfShapes(), 2);
  EXPECT_EQ(s.outputDir, "/tmp");
}

TEST(OptimizeParameters, ReferenceSphereXmlParsesUnchanged) {
  const std::string xml = std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks/sphere/sphere.xml";
  ScopedLogCapture capture(LogLevel::Warning);
  const Parameters p = parseParameterFile(xml, optimizeParameterTable(), kNoFiles);
  const OptimizeSettings s = optimizeSettingsFrom(p);
  EXPECT_EQ(s.schedule.numberOfParticles, std::vector<int>{32});
  EXPECT_DOUBLE_EQ(s.schedule.endingRegularization, 10.0);
  EXPECT_EQ(s.schedule.procrustesInterval, 1);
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
  EXPECT_NE(errorOf(kMin + "<domain_type>contour</domain_type>")
                .find("<domain_type> 'contour' is not a domain type (known: image, mesh)"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<shape_model>median</shape_model>").find("<shape_model> 'median' is not a shape model (known: mean"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<armijo>1.5</armijo>").find("tag <armijo> value 1.5 is out of range (must be [0.0001, 0.99])"),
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
  EXPECT_FALSE(s.schedule.procrustesRotationTranslation);
  EXPECT_EQ(capture.text().find("<narrow_band>"), std::string::npos);  // acted on since issue 10
  EXPECT_NE(capture.text().find("<use_shape_statistics_after>"), std::string::npos);
  EXPECT_DOUBLE_EQ(s.implicitDomain.narrowBand, 4.0);
  EXPECT_DOUBLE_EQ(optimizeSettingsFrom(parse(kMin + "<narrow_band>2.5</narrow_band>")).implicitDomain.narrowBand, 2.5);
}

// One source of defaults: the structs' default member values are the table's. The settings of a
// file with only the required tags, written back as XML and read again, resolve to the same value
// for every tag of the table as the bare file does; so do default-constructed structs.
TEST(OptimizeDefaults, StructDefaultsAreTheTablesDefaults) {
  OptimizeSettings s;  // every field default-constructed
  s.inputs = {"/tmp/a.nrrd", "/tmp/b.nrrd"};
  s.schedule.numberOfParticles = {32};
  const Parameters fromStructs = parse(optimizeParametersXml(s));
  const Parameters fromTable = parse(kMin);
  EXPECT_EQ(fromStructs.toXml(), fromTable.toXml());
  // and the reading side maps every tag onto the field that has its default
  const OptimizeSettings r = optimizeSettingsFrom(fromTable);
  OptimizeSettings expect = s;
  expect.outputDir = "/tmp";  // empty output_dir: the parameter file's folder
  expect.parameterFile = r.parameterFile;
  EXPECT_EQ(optimizeParametersXml(r), optimizeParametersXml(expect));
}

TEST(OptimizeDefaults, EveryTagRoundTripsThroughTheSettings) {
  // non-default values everywhere: reading the written file gives the same settings back
  OptimizeSettings s;
  s.inputs = {"/tmp/a.nrrd", "/tmp/b.nrrd", "/tmp/c.nrrd", "/tmp/d.nrrd"};
  s.domainsPerShape = 2;
  s.outputDir = "/tmp/out";
  s.schedule.numberOfParticles = {48, 20};
  s.schedule.processingMode = 2;
  s.schedule.adaptivityStrength = 0.25;
  s.schedule.optimizationIterations = 321;
  s.schedule.iterationsPerSplit = 77;
  s.schedule.initCriterion = 3.25e-7;
  s.schedule.earlyStopPatience = 4;
  s.schedule.procrustesMinimumPoints = 12;
  s.schedule.splitPlacement = 0;
  s.schedule.splitOffset = 0.7;
  s.schedule.relativeWeighting = 1.0 / 3.0;
  s.schedule.driftFreeInitialization = false;
  s.schedule.coverageSamples = 1234;
  s.schedule.meanModelIterations = 7;
  s.schedule.randomSeed = 99;
  s.schedule.optimizer.armijo = 0.3;
  s.schedule.optimizer.sufficientDecrease = false;
  s.schedule.optimizer.maxStepTrials = 17;
  s.schedule.optimizer.sampling.minSigma = 2e-5;
  s.implicitDomain.narrowBand = 6.5;
  s.implicitDomain.curvatureSmoothing = 1.5;
  s.implicitDomain.firstParticleDirection = {0.0, 1.0, 0.5};
  s.planes = {{}, {PlaneSpec{Vector3(1, 2, 3), Vector3(0, 0, 1)}}, {}, {}};
  s.spheres = {{SphereSpec{Vector3(0.5, 0, 0), -2.5}}, {}, {}, {}};
  s.fixedLandmarks = {{0, 3}, {2, 1}};
  s.meshBasedAttributes = true;
  s.useXyz = {false, true};
  s.useNormals = {true, true};
  s.attributesPerDomain = {0, 0};
  s.attributeScales = {10, 10, 10, 1, 1, 1, 2.5, 2.5, 2.5};
  s.schedule.normalEntropy = 0.75;
  s.schedule.normalEntropyScale = 4;
  s.geodesics.radiusFactor = 3;
  s.geodesics.verticesPerParticle = 8;
  s.geodesics.interpolation = "two_layer";
  s.geodesics.shortcutReport = true;
  s.geodesics.chordTolerance = 0.375;
  s.surfaceFeatures.landmarkScale = 2.5;
  s.surfaceFeatures.applyLog = true;
  s.surfaceFeatures.polylines = true;
  s.surfaceFeatures.snapTolerance = 0.75;
  s.surfaceFeatures.faceGradient = true;
  const std::string xml = optimizeParametersXml(s);
  const OptimizeSettings r = optimizeSettingsFrom(parse(xml));
  OptimizeSettings expect = s;
  expect.parameterFile = r.parameterFile;
  EXPECT_EQ(optimizeParametersXml(r), xml);
  EXPECT_DOUBLE_EQ(r.schedule.relativeWeighting, 1.0 / 3.0);
  EXPECT_EQ(r.fixedLandmarks, s.fixedLandmarks);
  EXPECT_EQ(r.geodesics.chordTolerance, 0.375);
  EXPECT_EQ(r.geodesics.interpolation, "two_layer");
  EXPECT_TRUE(r.surfaceFeatures.faceGradient);
  EXPECT_EQ(r.surfaceFeatures.snapTolerance, 0.75);
  ASSERT_EQ(r.planes[1].size(), 1u);
  EXPECT_NEAR((r.planes[1][0].normal - Vector3(0, 0, 1)).norm(), 0.0, 1e-15);
}

// PhaseSettings{} is the optimization phase of the default schedule (its term aside).
TEST(OptimizeDefaults, PhaseSettingsDefaultsAreTheDefaultOptimizationPhase) {
  ScheduleOptions o;
  o.numberOfParticles = {16};
  const PhaseSettings a;
  const PhaseSettings b = optimizationPhase(o);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.weight, b.weight);
  EXPECT_EQ(a.startRegularization, b.startRegularization);
  EXPECT_EQ(a.endRegularization, b.endRegularization);
  EXPECT_EQ(a.regularizationInterval, b.regularizationInterval);
  EXPECT_EQ(a.criterion, b.criterion);
  EXPECT_EQ(a.patience, b.patience);
  EXPECT_EQ(a.procrustesInterval, b.procrustesInterval);
  EXPECT_EQ(a.procrustes.scaling, b.procrustes.scaling);
  EXPECT_EQ(a.procrustes.rotation, b.procrustes.rotation);
  EXPECT_EQ(a.procrustes.translation, b.procrustes.translation);
  EXPECT_EQ(a.procrustes.minimumPoints, b.procrustes.minimumPoints);
  EXPECT_EQ(a.procrustes.tolerance, b.procrustes.tolerance);
  EXPECT_EQ(a.procrustes.maxIterations, b.procrustes.maxIterations);
  EXPECT_EQ(a.curvatureStrength, b.curvatureStrength);
  EXPECT_EQ(a.driftFree, b.driftFree);
  EXPECT_EQ(a.correspondence, nullptr);
  ASSERT_NE(b.correspondence, nullptr);
  EXPECT_EQ(b.correspondence->name(), "ensemble_entropy");
}

// Options set in C++ are checked against the table's ranges, with the XML reader's message.
TEST(OptimizeDefaults, LibraryOptionsAreValidatedByTag) {
  auto messageOf = [](const ScheduleOptions& o, int dps) {
    try {
      validateScheduleOptions(o, dps);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ScheduleOptions o;
  o.numberOfParticles = {16};
  EXPECT_EQ(messageOf(o, 1), "");
  EXPECT_EQ(messageOf(o, 2), "<number_of_particles> has 1 entries but there are 2 domains per shape");
  ScheduleOptions bad = o;
  bad.optimizer.armijo = 2;
  EXPECT_EQ(messageOf(bad, 1), "tag <armijo> value 2 is out of range (must be [0.0001, 0.99])");
  bad = o;
  bad.startingRegularization = 0;
  EXPECT_NE(messageOf(bad, 1).find("tag <starting_regularization> value 0 is out of range"), std::string::npos);
  bad = o;
  bad.relativeWeighting = std::nan("");
  EXPECT_EQ(messageOf(bad, 1), "tag <relative_weighting> value nan is not finite");
  bad = o;
  bad.numberOfParticles = {0};
  EXPECT_NE(messageOf(bad, 1).find("tag <number_of_particles> value 0 is out of range"), std::string::npos);
  bad = o;
  bad.shapeModel = "median";
  EXPECT_NE(messageOf(bad, 1).find("<shape_model> 'median' is not a shape model"), std::string::npos);
  bad = o;
  bad.optimizer.minTimeStep = 20;
  EXPECT_EQ(messageOf(bad, 1), "<min_time_step> 20 exceeds <max_time_step> 10");
  EXPECT_NE(errorOf(kMin + "<min_time_step>20</min_time_step>").find("<min_time_step> 20 exceeds <max_time_step> 10"),
            std::string::npos);
}

// The reference's tags pick the time models (notes §2.1): explanatory_variable -> regression,
// with timepts_per_subject > 1 -> mixed effects (individual-major subjects).
TEST(OptimizeParameters, ExplanatoryVariableChoosesTheTimeModel) {
  const OptimizeSettings r = optimizeSettingsFrom(parse(kMin + "<explanatory_variable>1 2.5</explanatory_variable>"));
  EXPECT_EQ(r.schedule.shapeModel, "regression");
  EXPECT_EQ(r.schedule.shapeModelInput.explanatory, (std::vector<double>{1, 2.5}));
  const std::string four = "<number_of_particles>32</number_of_particles>\n<inputs>a.nrrd b.nrrd c.nrrd d.nrrd</inputs>\n";
  const OptimizeSettings m =
      optimizeSettingsFrom(parse(four + "<explanatory_variable>1 2 1 3</explanatory_variable><timepts_per_subject>2</timepts_per_subject>"));
  EXPECT_EQ(m.schedule.shapeModel, "mixed_effects");
  EXPECT_EQ(m.schedule.shapeModelInput.subjects, (std::vector<std::string>{"0", "0", "1", "1"}));
  EXPECT_EQ(optimizeSettingsFrom(parse(kMin)).schedule.shapeModel, "mean");
  EXPECT_NE(errorOf(kMin + "<explanatory_variable>1 2 3</explanatory_variable>")
                .find("<explanatory_variable> has 3 values but there are 2 shapes"),
            std::string::npos);
  EXPECT_NE(errorOf(four + "<explanatory_variable>1 2 1 3</explanatory_variable><timepts_per_subject>3</timepts_per_subject>")
                .find("<timepts_per_subject> 3 does not divide the 4 shapes"),
            std::string::npos);
  // written back and read again: the same model and data
  EXPECT_EQ(optimizeParametersXml(optimizeSettingsFrom(parse(optimizeParametersXml(m)))), optimizeParametersXml(m));
}

// The reference's attribute tags (issue 12 item 3): acted on, with their counts checked at the tag.
TEST(OptimizeParameters, AttributeTagsAreReadAndTheirCountsChecked) {
  const OptimizeSettings s = optimizeSettingsFrom(
      parse(kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_xyz>0</use_xyz>\n<use_normals>1</use_normals>\n"
                   "<attribute_scales>1.0 2.0 3.0</attribute_scales>\n"));
  EXPECT_TRUE(s.meshBasedAttributes);
  EXPECT_EQ(s.useNormals, std::vector<bool>{true});
  EXPECT_EQ(s.useXyz, std::vector<bool>{false});
  EXPECT_EQ(s.attributeScales, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(s.schedule.normalEntropy, 0.0);  // off by default
  EXPECT_EQ(s.schedule.normalEntropyScale, 10.0);
  // no positions in the correspondence: an unset split_placement is the consensus split (0)
  EXPECT_EQ(s.schedule.splitPlacement, 0);
  const std::string normalsOnly = kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_xyz>0</use_xyz>\n"
                                         "<use_normals>1</use_normals>\n<attribute_scales>1 1 1</attribute_scales>\n";
  EXPECT_EQ(optimizeSettingsFrom(parse(normalsOnly + "<split_placement>1</split_placement>\n")).schedule.splitPlacement, 1);
  EXPECT_EQ(optimizeSettingsFrom(parse(kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_xyz>1</use_xyz>\n"
                                              "<attribute_scales>1 1 1</attribute_scales>\n"))
                .schedule.splitPlacement,
            1);
  EXPECT_EQ(optimizeSettingsFrom(parse(kMin)).schedule.splitPlacement, 1);
  const std::string few = errorOf(kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_normals>1</use_normals>\n"
                                         "\n<attribute_scales>1 1 1 1</attribute_scales>\n");
  EXPECT_NE(few.find("p.xml:7"), std::string::npos) << few;
  EXPECT_NE(few.find("<attribute_scales> has 4 numbers; the attributes need 3"), std::string::npos) << few;
  EXPECT_NE(errorOf(kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_normals>1 0</use_normals>\n"
                           "<attribute_scales>1 1 1</attribute_scales>\n")
                .find("<use_normals> has 2 entries but <domains_per_shape> is 1"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n").find("no attribute is on"),
            std::string::npos);
  EXPECT_NE(errorOf(kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_normals>1</use_normals>\n"
                           "<attributes_per_domain>2</attributes_per_domain>\n<attribute_scales>1 1 1 1 1</attribute_scales>\n")
                .find("<attributes_per_domain> needs <attribute_files> (.fea) or <attribute_point_data>"),
            std::string::npos);
  // per-vertex attributes (issue 13): one scale each after xyz / normals, one .fea file each per shape
  const std::string fea = errorOf(kMin + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_normals>1</use_normals>\n"
                                         "<attributes_per_domain>2</attributes_per_domain>\n<attribute_scales>1 1 1 1</attribute_scales>\n"
                                         "<attribute_files>a.fea</attribute_files>\n");
  EXPECT_NE(fea.find("<attribute_scales> has 4 numbers; the attributes need 5: per domain type 3 (2) for use_xyz, then 3 "
                     "(2) for use_normals, then one per attributes_per_domain"),
            std::string::npos)
      << fea;
  EXPECT_NE(fea.find("<attribute_files> has 1 files; 2 shapes with 2 attributes each need 4"), std::string::npos) << fea;
  EXPECT_NE(errorOf(kMin + "<use_normals>yes</use_normals>\n").find("use_normals"), std::string::npos);
  EXPECT_NE(errorOf(kMin + "<normal_entropy>-1</normal_entropy>\n").find("normal_entropy"), std::string::npos);
  // without mesh_based_attributes the lists are read but not checked (v5.2 reads them only then)
  EXPECT_EQ(errorOf(kMin + "<use_normals>1</use_normals>\n"), "");
}
