// pssm-geodesics end to end: the scripting form, landmarks mode, XML parameters, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "MeshShapes.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/Parameters.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Mesh/LandmarkDistance.h"
#include "pssm/Mesh/MeshFIM.h"

namespace fs = std::filesystem;

namespace pssm {
namespace {

class GeodesicsTool : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pssm-geodesics-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    mesh_ = testing::icosphere(6);  // 362 vertices
    meshPath_ = (dir_ / "sphere.vtk").string();
    writeMesh(meshPath_, mesh_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int run(const std::string& args, std::string* err = nullptr) {
    const std::string errPath = (dir_ / "stderr.txt").string();
    const int rc = std::system((std::string(PSSM_TOOL_DIR) + "/pssm-geodesics " + args + " 2> " + errPath).c_str());
    if (err) {
      std::ifstream in(errPath);
      std::stringstream ss;
      ss << in.rdbuf();
      *err = ss.str();
    }
    return WEXITSTATUS(rc);
  }
  std::vector<std::string> lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }

  fs::path dir_;
  TriangleMesh mesh_;
  std::string meshPath_;
};

TEST_F(GeodesicsTool, DistanceCsvScriptingForm) {
  const std::string csv = (dir_ / "out.csv").string();
  ASSERT_EQ(run("distance --mesh " + meshPath_ + " --source-vertices 3,17 --csv " + csv), 0);
  const auto rows = lines(csv);
  ASSERT_EQ(rows.size(), static_cast<size_t>(mesh_.numVertices() + 1));
  EXPECT_EQ(rows[0], "vertex,distance");
  GeodesicSources s;
  s.vertices = {3, 17};
  const auto expected = MeshFIM(readMesh(meshPath_)).solve(s);
  for (int i = 0; i < mesh_.numVertices(); ++i)
    EXPECT_EQ(rows[i + 1], std::to_string(i) + "," + formatDouble17(expected[i])) << i;
  EXPECT_EQ(rows[4], "3,0");
}

TEST_F(GeodesicsTool, LandmarksModeWritesOneArrayPerLandmark) {
  PointMatrix lms(2, 3);
  lms << 0, 0, 1.2, 0.5, -0.5, 0.4;
  const std::string lmPath = (dir_ / "lm.particles").string();
  writeParticles(lmPath, lms);
  const std::string vtk = (dir_ / "out.vtk").string(), csv = (dir_ / "lm.csv").string();
  ASSERT_EQ(run("landmarks --mesh " + meshPath_ + " --landmarks " + lmPath + " --output " + vtk + " --csv " + csv), 0);
  const TriangleMesh out = readMesh(vtk);
  ASSERT_EQ(out.pointData.count("landmark_0"), 1u);
  ASSERT_EQ(out.pointData.count("landmark_1"), 1u);
  const MeshFIM fim(mesh_);
  const auto fields = landmarkDistances(fim, readMesh(meshPath_), {lms.row(0).transpose(), lms.row(1).transpose()});
  for (int i = 0; i < mesh_.numVertices(); ++i) {
    EXPECT_NEAR(out.pointData.at("landmark_0")(i, 0), fields[0][i], 1e-6 * (1 + fields[0][i]));
    EXPECT_NEAR(out.pointData.at("landmark_1")(i, 0), fields[1][i], 1e-6 * (1 + fields[1][i]));
  }
  const auto rows = lines(csv);
  EXPECT_EQ(rows[0], "vertex,landmark_0,landmark_1");
  EXPECT_EQ(rows.size(), static_cast<size_t>(mesh_.numVertices() + 1));
}

TEST_F(GeodesicsTool, CurvePointsSource) {
  PointMatrix poly(13, 3);
  for (int j = 0; j <= 12; ++j) poly.row(j) << 1.1 * std::cos(2 * M_PI * j / 12), 1.1 * std::sin(2 * M_PI * j / 12), 0;
  const std::string path = (dir_ / "curve.particles").string(), csv = (dir_ / "curve.csv").string();
  writeParticles(path, poly);
  ASSERT_EQ(run("distance --mesh " + meshPath_ + " --curve-points " + path + " --csv " + csv), 0);
  std::vector<Eigen::Vector3d> pts;
  for (int j = 0; j <= 12; ++j) pts.push_back(poly.row(j).transpose());
  const TriangleMesh m = readMesh(meshPath_);
  const auto expected = polylineDistance(MeshFIM(m), m, pts);
  const auto rows = lines(csv);
  ASSERT_EQ(rows.size(), static_cast<size_t>(mesh_.numVertices() + 1));
  for (int i = 0; i < mesh_.numVertices(); ++i) {
    EXPECT_EQ(rows[i + 1], std::to_string(i) + "," + formatDouble17(expected[i])) << i;
    EXPECT_NEAR(expected[i], std::abs(std::asin(m.V(i, 2) / m.V.row(i).norm())), 0.06);  // coarse mesh: h ~ 0.18
  }
}

TEST_F(GeodesicsTool, TwoSlotCoffeeBeanFromPssmGenerate) {
  const std::string gen = std::string(PSSM_TOOL_DIR) + "/pssm-generate";
  if (!fs::exists(gen)) GTEST_SKIP() << "pssm-generate not built";
  const std::string xml = (dir_ / "bean.xml").string(), out = (dir_ / "beans").string();
  std::ofstream(xml) << "<family>coffee_bean</family>\n<count>1</count>\n<slots>2</slots>\n<write_meshes>1</write_meshes>\n"
                        "<mesh_extension>.vtk</mesh_extension>\n";
  ASSERT_EQ(std::system((gen + " " + xml + " --output-dir " + out + " -q").c_str()), 0);
  const std::string mesh = out + "/coffee_bean_000.vtk", lms = out + "/coffee_bean_000.particles";
  const std::string vtk = (dir_ / "bean_geo.vtk").string(), csv = (dir_ / "bean_geo.csv").string();
  ASSERT_EQ(run("landmarks --mesh " + mesh + " --landmarks " + lms + " --output " + vtk + " --csv " + csv), 0);
  const PointMatrix L = readParticles(lms, 3);
  ASSERT_EQ(L.rows(), 7);  // 3 per slot + 1 on the ridge
  const TriangleMesh m = readMesh(vtk);
  EXPECT_EQ(lines(csv)[0], "vertex,landmark_0,landmark_1,landmark_2,landmark_3,landmark_4,landmark_5,landmark_6");
  for (int k = 0; k < 7; ++k) {
    const Eigen::VectorXd f = m.pointData.at("landmark_" + std::to_string(k)).col(0);
    const SurfacePoint p = closestSurfacePoint(m, L.row(k).transpose());
    const Eigen::Vector3d x = surfacePosition(m, p);
    EXPECT_LT((x - L.row(k).transpose()).norm(), 0.5);  // landmarks lie on the generated surface
    for (int i = 0; i < m.numVertices(); ++i) {
      ASSERT_TRUE(std::isfinite(f[i]));
      // a geodesic is never shorter than the chord (float storage in the VTK file: 1e-6)
      EXPECT_GE(f[i], (m.V.row(i).transpose() - x).norm() * (1 - 1e-6) - 1e-5) << k << " " << i;
    }
  }
}

TEST_F(GeodesicsTool, SpeedArrayScalesDistances) {
  TriangleMesh m = mesh_;
  m.pointData["speed"] = Eigen::VectorXd::Constant(m.numVertices(), 4.0);
  const std::string path = (dir_ / "speed.vtk").string(), a = (dir_ / "a.csv").string(), b = (dir_ / "b.csv").string();
  writeMesh(path, m);
  ASSERT_EQ(run("distance --mesh " + path + " --source-vertices 7 --csv " + a), 0);
  ASSERT_EQ(run("distance --mesh " + path + " --source-vertices 7 --speed-array speed --csv " + b), 0);
  const auto ra = lines(a), rb = lines(b);
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t i = 1; i < ra.size(); ++i) {
    const double da = std::stod(ra[i].substr(ra[i].find(',') + 1)), db = std::stod(rb[i].substr(rb[i].find(',') + 1));
    EXPECT_NEAR(db, da / 4, 1e-6 * da);
  }
  std::string err;
  EXPECT_EQ(run("distance --mesh " + path + " --source-vertices 7 --speed-array nope --csv " + b, &err), 2);
  EXPECT_NE(err.find("no one-component point-data array named 'nope'"), std::string::npos) << err;
}

TEST_F(GeodesicsTool, XmlParametersAndStopDistance) {
  const std::string xml = (dir_ / "geo.xml").string(), csv = (dir_ / "x.csv").string();
  std::ofstream(xml) << "<mesh>sphere.vtk</mesh>\n<source_vertices>0</source_vertices>\n<csv>x.csv</csv>\n"
                        "<max_distance>0.5</max_distance>\n<local_update>planar</local_update>\n";
  ASSERT_EQ(run(xml), 0);
  const auto rows = lines(csv);
  ASSERT_EQ(rows.size(), static_cast<size_t>(mesh_.numVertices() + 1));
  int far = 0;
  for (size_t i = 1; i < rows.size(); ++i) far += rows[i].find(",inf") != std::string::npos;
  EXPECT_GT(far, mesh_.numVertices() / 2);
}

TEST_F(GeodesicsTool, BadInputExitsWithTwoAndAClearMessage) {
  const std::string csv = (dir_ / "bad.csv").string();
  std::string err;
  EXPECT_EQ(run("distance --mesh " + meshPath_ + " --source-vertices 1,9999 --csv " + csv, &err), 2);
  EXPECT_NE(err.find("source vertex 9999 is out of range (the mesh has 362 vertices)"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_EQ(run("distance --mesh " + meshPath_ + " --source-vertices 1,x --csv " + csv, &err), 2);
  EXPECT_NE(err.find("--source-vertices"), std::string::npos) << err;
  EXPECT_EQ(run("distance --mesh " + (dir_ / "missing.vtk").string() + " --source-vertices 1 --csv " + csv, &err), 2);
  EXPECT_NE(err.find("missing.vtk"), std::string::npos) << err;
  EXPECT_EQ(run("distance --mesh " + meshPath_ + " --csv " + csv, &err), 2);
  EXPECT_NE(err.find("mode distance needs sources"), std::string::npos) << err;
  EXPECT_EQ(run("distance --mesh " + meshPath_ + " --source-vertices 1 --update fast --csv " + csv, &err), 2);
  EXPECT_NE(err.find("local_update must be 'virtual_source' or 'planar', not 'fast'"), std::string::npos) << err;
  EXPECT_EQ(run("landmarks --mesh " + meshPath_ + " --csv " + csv, &err), 2);
  EXPECT_NE(err.find("mode landmarks needs a landmarks file"), std::string::npos) << err;
  EXPECT_EQ(run("distance --mesh " + meshPath_ + " --source-vertices 1 --csv " + meshPath_, &err), 2);
  EXPECT_FALSE(fs::exists(csv));
}

}  // namespace
}  // namespace pssm
