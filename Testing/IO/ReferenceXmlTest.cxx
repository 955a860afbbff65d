// The reader handles the reference system's own parameter files (Testing/data/reference/shapeworks):
// no root element, comments, multi-line lists, headers with and without encoding. The tables
// below list the v5.2/v6 optimizer tags and the v1.4 groom/analysis tags those files use; each
// stage's own table (Libs/<Stage>) must accept the same files for that stage.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>

#include <gtest/gtest.h>

#include "pssm/IO/Parameters.h"

namespace fs = std::filesystem;

namespace pssm {

namespace {

const std::string kData = std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks";

// Optimizer tags (reference notes §2.1/§2.2), with the cross checks the reference performs.
const ParameterTable& optimizerTable() {
  static const ParameterTable t = [] {
    ParameterTable t("reference-optimize", "v5.2/v6 optimizer tags used by the reference test files");
    t.add("domains_per_shape", ParamType::Int, "1", "").atLeast(1);
    t.addNoDefault("number_of_particles", ParamType::IntList, "").requiredTag().atLeast(1);
    t.addNoDefault("inputs", ParamType::PathList, "").requiredTag().input();
    t.add("iterations_per_split", ParamType::Int, "1000", "").atLeast(0);
    t.add("optimization_iterations", ParamType::Int, "2000", "").atLeast(0);
    t.add("starting_regularization", ParamType::Double, "1000", "").atLeast(0);
    t.add("ending_regularization", ParamType::Double, "1", "").atLeast(0);
    t.add("checkpointing_interval", ParamType::Int, "50", "").atLeast(0);
    t.add("keep_checkpoints", ParamType::Int, "0", "").atLeast(0);
    t.add("procrustes_scaling", ParamType::Bool, "1", "");
    t.add("procrustes_interval", ParamType::Int, "3", "").atLeast(0);
    t.add("verbosity", ParamType::Int, "0", "").range(0, 5);
    t.add("output_dir", ParamType::Path, "", "");
    t.add("domain_type", ParamType::String, "image", "");
    t.add("save_init_splits", ParamType::Bool, "0", "");
    t.add("adaptivity_mode", ParamType::Int, "0", "").range(0, 3);
    t.add("initial_relative_weighting", ParamType::Double, "0.05", "").atLeast(0);
    t.add("relative_weighting", ParamType::Double, "1", "").atLeast(0);
    t.add("num_planes_per_input", ParamType::IntList, "", "").atLeast(0);
    t.add("cutting_planes", ParamType::DoubleList, "", "");
    t.add("spheres_per_domain", ParamType::IntList, "", "").atLeast(0);
    t.add("sphere_radii", ParamType::DoubleList, "", "");
    t.add("sphere_centers", ParamType::DoubleList, "", "");
    t.add("fixed_domains", ParamType::IntList, "", "").atLeast(0);
    t.add("point_files", ParamType::PathList, "", "");
    t.add("mesh_based_attributes", ParamType::Bool, "0", "");
    t.add("use_xyz", ParamType::BoolList, "", "");
    t.add("use_normals", ParamType::BoolList, "", "");
    t.add("attribute_scales", ParamType::DoubleList, "", "");
    t.add("output_points_prefix", ParamType::String, "", "");  // v1.4 run files
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const size_t shapes = p.getPathList("inputs").size();
      auto sum = [](const std::vector<int>& v) { return std::accumulate(v.begin(), v.end(), size_t(0)); };
      const auto planes = p.getIntList("num_planes_per_input");
      if (!planes.empty() && planes.size() != shapes)
        issues.push_back(p.issue("num_planes_per_input", "one count per input expected"));
      if (p.getDoubleList("cutting_planes").size() != 9 * sum(planes))
        issues.push_back(p.issue("cutting_planes", "9 numbers per plane expected"));
      const auto spheres = p.getIntList("spheres_per_domain");
      if (!spheres.empty() && spheres.size() != shapes)
        issues.push_back(p.issue("spheres_per_domain", "one count per input expected"));
      if (p.getDoubleList("sphere_radii").size() != sum(spheres))
        issues.push_back(p.issue("sphere_radii", "one radius per sphere expected"));
      if (p.getDoubleList("sphere_centers").size() != 3 * sum(spheres))
        issues.push_back(p.issue("sphere_centers", "3 numbers per sphere expected"));
      if (p.getIntList("number_of_particles").size() != size_t(p.getInt("domains_per_shape")))
        issues.push_back(p.issue("number_of_particles", "one count per domain expected"));
    });
    return t;
  }();
  return t;
}

// v1.4 ShapeWorksGroom tags (reference notes §3.1).
const ParameterTable& groomTable() {
  static const ParameterTable t = [] {
    ParameterTable t("reference-groom", "v1.4 groom tags");
    t.addNoDefault("inputs", ParamType::PathList, "").requiredTag();
    t.addNoDefault("outputs", ParamType::PathList, "").requiredTag();
    t.add("background", ParamType::Double, "0", "");
    t.add("foreground", ParamType::Double, "1", "");
    t.add("pad", ParamType::Int, "0", "").atLeast(0);
    t.add("transform_file", ParamType::Path, "", "");
    t.add("antialias_iterations", ParamType::Int, "50", "").atLeast(0);
    t.add("blur_sigma", ParamType::Double, "1", "").atLeast(0);
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      if (p.getPathList("inputs").size() != p.getPathList("outputs").size())
        issues.push_back(p.issue("outputs", "one output per input expected"));
    });
    return t;
  }();
  return t;
}

// Analysis files (v1.4 torus.analysis.xml and the newer analyze.xml).
const ParameterTable& analysisTable() {
  static const ParameterTable t = [] {
    ParameterTable t("reference-analyze", "analysis tags");
    t.addNoDefault("point_files", ParamType::PathList, "").requiredTag();
    t.add("distance_transform_files", ParamType::PathList, "", "");
    t.add("world_point_files", ParamType::PathList, "", "");
    t.add("local_point_files", ParamType::PathList, "", "");
    return t;
  }();
  return t;
}

const ParameterTable& tableFor(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.find("groom") != std::string::npos) return groomTable();
  if (name.find("analy") != std::string::npos) return analysisTable();
  return optimizerTable();
}

Parameters parseReference(const std::string& relative) {
  ParseOptions o;
  o.checkInputFiles = false;  // their inputs (distance transforms) are not shipped
  const std::string path = kData + "/" + relative;
  return parseParameterFile(path, tableFor(path), o);
}

std::vector<std::string> baseNames(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const auto& p : paths) out.push_back(fs::path(p).filename().string());
  return out;
}

class ReferenceXml : public ::testing::Test {
protected:
  void SetUp() override {
    if (!fs::is_directory(kData))
      FAIL() << "reference data not found at " << kData << " (Testing/data/reference in the source tree)";
  }
};

}  // namespace

TEST_F(ReferenceXml, EveryReferenceFileParses) {
  ParseOptions o;
  o.checkInputFiles = false;
  int parsed = 0;
  for (const auto& e : fs::recursive_directory_iterator(kData)) {
    if (e.path().extension() != ".xml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW({
      try {
        parseParameterFile(e.path().string(), tableFor(e.path()), o);
      } catch (const ParseError& err) {
        ADD_FAILURE() << err.what();
        throw;
      }
    });
    ++parsed;
  }
  // sphere, torus x3, hemisphere, xml/*/*.xml (7) and xml/*/optimize/*.xml (3)
  EXPECT_EQ(parsed, 15);
}

TEST_F(ReferenceXml, SphereValues) {
  Parameters p = parseReference("sphere/sphere.xml");
  EXPECT_EQ(p.getIntList("number_of_particles"), std::vector<int>{32});
  EXPECT_EQ(p.getInt("iterations_per_split"), 1000);
  EXPECT_DOUBLE_EQ(p.getDouble("starting_regularization"), 1000.0);
  EXPECT_DOUBLE_EQ(p.getDouble("ending_regularization"), 10.0);
  EXPECT_EQ(p.getInt("optimization_iterations"), 1000);
  EXPECT_EQ(p.getInt("checkpointing_interval"), 20);
  EXPECT_TRUE(p.getBool("procrustes_scaling"));
  EXPECT_EQ(p.getInt("procrustes_interval"), 1);
  EXPECT_EQ(p.getInt("verbosity"), 3);
  EXPECT_EQ(p.getPath("output_dir"), fs::absolute(kData + "/sphere/output").lexically_normal().string());
  EXPECT_EQ(baseNames(p.getPathList("inputs")),
            (std::vector<std::string>{"sphere10_DT.nrrd", "sphere20_DT.nrrd", "sphere30_DT.nrrd", "sphere40_DT.nrrd"}));
  EXPECT_EQ(p.line("inputs"), 16);
  EXPECT_FALSE(p.given("domains_per_shape"));
}

TEST_F(ReferenceXml, CuttingPlaneLists) {
  Parameters p = parseReference("xml/cutting_plane_multi/cutting_plane.xml");
  EXPECT_EQ(p.getIntList("num_planes_per_input"), (std::vector<int>{3, 3, 3, 3}));
  const auto planes = p.getDoubleList("cutting_planes");
  ASSERT_EQ(planes.size(), 108u);
  EXPECT_EQ(std::vector<double>(planes.begin(), planes.begin() + 9),
            (std::vector<double>{10, 10, 0, -10, -10, 0, 10, -10, 0}));
  EXPECT_EQ(std::vector<double>(planes.end() - 9, planes.end()),
            (std::vector<double>{0, 10, 10, 0, -10, 10, 0, 10, -10}));
  EXPECT_EQ(p.getInt("adaptivity_mode"), 0);
  EXPECT_FALSE(p.getBool("save_init_splits"));
}

TEST_F(ReferenceXml, SphereConstraintLists) {
  Parameters p = parseReference("xml/sphere_constraint/sphere_constraint.xml");
  EXPECT_EQ(p.getIntList("spheres_per_domain"), (std::vector<int>{25, 25, 25, 25}));
  const auto radii = p.getDoubleList("sphere_radii");
  ASSERT_EQ(radii.size(), 100u);
  EXPECT_EQ(radii[0], 5.0);
  EXPECT_EQ(radii[25], 10.0);
  EXPECT_EQ(radii[99], 10.0);
  const auto centers = p.getDoubleList("sphere_centers");
  ASSERT_EQ(centers.size(), 300u);
  EXPECT_EQ(centers[3], 10.0);  // second center "10.0 0.0 0"
  EXPECT_EQ(centers[4], 0.0);
  EXPECT_EQ(centers[6], 9.659258262890683);
  EXPECT_DOUBLE_EQ(p.getDouble("ending_regularization"), 0.001);
}

TEST_F(ReferenceXml, MeshAttributesAndFixedDomains) {
  Parameters n = parseReference("xml/use_normals/use_normals.xml");
  EXPECT_TRUE(n.getBool("mesh_based_attributes"));
  EXPECT_EQ(n.getBoolList("use_xyz"), std::vector<bool>{false});
  EXPECT_EQ(n.getBoolList("use_normals"), std::vector<bool>{true});
  EXPECT_EQ(n.getDoubleList("attribute_scales"), (std::vector<double>{1, 1, 1}));
  EXPECT_DOUBLE_EQ(n.getDouble("initial_relative_weighting"), 0.1);
  Parameters f = parseReference("xml/fixed_domain/fixed_domain.xml");
  EXPECT_EQ(f.getIntList("fixed_domains"), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(f.getPathList("point_files").size(), 4u);
  Parameters h = parseReference("hemisphere/hemisphere.xml");
  EXPECT_EQ(h.getString("domain_type"), "mesh");
  EXPECT_EQ(h.getInt("verbosity"), 5);
  EXPECT_EQ(baseNames(h.getPathList("inputs")), (std::vector<std::string>{"hemisphere00.ply", "hemisphere01.ply"}));
}

TEST_F(ReferenceXml, V14GroomRunAndAnalysisFiles) {
  Parameters g = parseReference("torus/torus.groom.xml");  // encoding="UTF-8" header, comments
  EXPECT_EQ(g.getDouble("background"), 0.0);
  EXPECT_EQ(g.getDouble("foreground"), 1.0);
  EXPECT_EQ(g.getInt("pad"), 10);
  EXPECT_EQ(g.getInt("antialias_iterations"), 100);
  EXPECT_EQ(g.getDouble("blur_sigma"), 2.0);
  EXPECT_EQ(fs::path(g.getPath("transform_file")).filename(), "torus.transform");
  EXPECT_EQ(g.getPathList("inputs").size(), 10u);
  EXPECT_EQ(fs::path(g.getPathList("outputs")[9]).filename(), "torus.09_DT.nrrd");
  Parameters r = parseReference("torus/torus.run.xml");
  EXPECT_EQ(r.getIntList("number_of_particles"), std::vector<int>{128});
  EXPECT_EQ(r.getString("output_points_prefix"), "torus");
  Parameters a = parseReference("torus/torus.analysis.xml");  // multi-line comment, tabs after the list
  const auto pts = a.getPathList("point_files");
  ASSERT_EQ(pts.size(), 10u);
  EXPECT_EQ(fs::path(pts[0]).filename(), "torus.00.wpts");
  EXPECT_EQ(a.line("point_files"), 5);
  Parameters z = parseReference("xml/use_normals/analyze.xml");  // no <?xml?> header at all
  EXPECT_EQ(z.getPathList("local_point_files").size(), 4u);
}

TEST_F(ReferenceXml, ReferenceFileWithATypoFailsWithLine) {
  // The real sphere.xml text with one tag misspelled: the reader must say where.
  std::ifstream in(kData + "/sphere/sphere.xml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("procrustes_interval");
  text.replace(at, 19, "procrustes_intervall");
  text.replace(text.find("procrustes_interval", at + 21), 19, "procrustes_intervall");
  try {
    parseParameterText(text, "sphere.xml", optimizerTable(), ParseOptions{false});
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "sphere.xml:9: unknown tag <procrustes_intervall> (did you mean <procrustes_interval>?)");
  }
}

}  // namespace pssm
