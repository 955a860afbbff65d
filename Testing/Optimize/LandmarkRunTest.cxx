// pssm-optimize with geodesic distance-to-landmark features (issue 13): on spheres whose three
// landmarks are rotated from shape to shape, the landmark features (alone, use_xyz 0) make the
// correspondence follow the landmarks, on image and on mesh domains, and positions alone do not;
// byte-identical for 1 and 2 threads and on resume; .fea attributes run; bad landmark files stop
// the run before any output with the file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <Eigen/Geometry>

#include "MeshShapes.h"
#include "OptimizeTestSupport.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {

constexpr double kRadius = 8.0;
const double kAngles[3] = {0.0, 0.35, 0.7};  // rotation of each shape's landmarks about (1, 1, 1)

Eigen::Matrix3d rotationOf(int k) { return Eigen::AngleAxisd(kAngles[k], Vector3(1, 1, 1).normalized()).toRotationMatrix(); }

// Three landmarks (the +x, +y, +z directions rotated by shape k's rotation), as a CSV.
std::string writeLandmarks(const std::string& dir, int k) {
  const std::string f = dir + "/lm" + std::to_string(k) + ".csv";
  std::ofstream o(f);
  o << "label,x,y,z\n";
  const char* names[3] = {"east", "north", "top"};
  for (int a = 0; a < 3; ++a) {
    const Vector3 p = kRadius * (rotationOf(k) * Vector3::Unit(a));
    o << names[a] << "," << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  return f;
}

std::string writeSphere(const std::string& dir, int k, bool mesh) {
  if (mesh) {
    const std::string f = dir + "/sphere" + std::to_string(k) + ".ply";
    writeMesh(f, pssm::testing::icosphere(12, kRadius));
    return f;
  }
  const std::string f = dir + "/sphere" + std::to_string(k) + ".nrrd";
  writeAnalyticDT<3>(f, 40, 0.5, [](const PointD<3>& x) { return x.norm() - kRadius; });
  return f;
}

const std::string kSchedule =
    "<number_of_particles>64</number_of_particles>\n<iterations_per_split>30</iterations_per_split>\n"
    "<optimization_iterations>150</optimization_iterations>\n<starting_regularization>10</starting_regularization>\n"
    "<ending_regularization>0.1</ending_regularization>\n<procrustes_scaling>0</procrustes_scaling>\n"
    "<checkpointing_interval>20</checkpointing_interval>\n<save_init_splits>0</save_init_splits>\n"
    "<relative_weighting>10</relative_weighting>\n";

struct Cohort {
  std::string dir;
  std::vector<std::string> inputs, landmarks;
};

Cohort cohort(const std::string& name, bool mesh) {
  Cohort c;
  c.dir = freshDirectory(name);
  for (int k = 0; k < 3; ++k) {
    c.inputs.push_back(writeSphere(c.dir, k, mesh));
    c.landmarks.push_back(writeLandmarks(c.dir, k));
  }
  return c;
}

std::string landmarkTags(const Cohort& c, const std::string& extra = "") {
  std::string s = "<use_geodesic_landmark_features>1</use_geodesic_landmark_features>\n<landmark_files>";
  for (const auto& f : c.landmarks) s += fs::path(f).filename().string() + " ";
  return s + "</landmark_files>\n" + extra;
}

// Mean angle (degrees) between particle j of shape k and of shape 0, both in their landmark frame
// (R_k^T x): 0 when the correspondence follows the landmarks.
double landmarkFrameAngle(const RunSummary& s) {
  const PointMatrix p0 = readParticles(s.localFiles[0]);
  double sum = 0;
  int n = 0;
  for (int k = 1; k < 3; ++k) {
    const PointMatrix pk = readParticles(s.localFiles[std::size_t(k)]);
    for (Eigen::Index j = 0; j < p0.rows(); ++j) {
      const Vector3 a = rotationOf(0).transpose() * p0.row(j).transpose();
      const Vector3 b = rotationOf(k).transpose() * pk.row(j).transpose();
      sum += std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
      ++n;
    }
  }
  return sum / n;
}

void expectLandmarksFollowed(bool mesh) {
  const Cohort c = cohort(mesh ? "lm-run-mesh" : "lm-run-image", mesh);
  const double apos = landmarkFrameAngle(runXml(c.dir, inputsXml(c.inputs, kSchedule)));
  const RunSummary lm = runXml(c.dir, inputsXml(c.inputs, kSchedule + landmarkTags(c, "<use_xyz>0</use_xyz>\n")));
  const double alm = landmarkFrameAngle(lm);
  std::cout << "[measure] " << (mesh ? "mesh" : "image") << " spheres, landmarks rotated by 0/20/40 deg: mean angle "
            << "in the landmark frame, positions " << apos << " deg, landmark features " << alm << " deg\n";
  EXPECT_GT(apos, 15.0);       // positions ignore where the landmarks are
  EXPECT_LT(alm, 0.3 * apos);  // the landmark features follow them
  for (const auto& f : lm.localFiles) EXPECT_EQ(readParticles(f).rows(), 64);
  ASSERT_EQ(lm.surfaceFeatures.size(), 3u);  // the set-up is reported per domain
  for (const auto& f : lm.surfaceFeatures) {
    EXPECT_EQ(f.landmarks, 3);
    EXPECT_EQ(f.landmarkPoints, 3);
    EXPECT_GT(f.vertices, 1000);
    EXPECT_LT(f.maxSnap, 0.2);
    EXPECT_GT(f.setupSeconds, 0.0);
  }
  EXPECT_NE(readFileBytes(c.dir + "/out/optimize_summary.json").find("\"surface_features\""), std::string::npos);
}

}  // namespace

TEST(LandmarkRun, ImageDomainsFollowTheLandmarks) { expectLandmarksFollowed(false); }

TEST(LandmarkRun, MeshDomainsFollowTheLandmarks) { expectLandmarksFollowed(true); }

TEST(LandmarkRun, ByteIdenticalForOneAndTwoThreadsAndResumeIsTheSame) {
  const Cohort c = cohort("lm-threads", true);
  const std::string xml = inputsXml(c.inputs, kSmallSchedule + landmarkTags(c, "<apply_log>1</apply_log>\n"));
  auto outputs = [&] {
    std::vector<std::string> out;
    for (int i = 0; i < 3; ++i)
      for (const char* kind : {"_local.particles", "_world.particles"})
        out.push_back(readFileBytes(c.dir + "/out/sphere" + std::to_string(i) + kind));
    out.push_back(readFileBytes(c.dir + "/out/energy.csv"));
    return out;
  };
  const auto runs = outputsAcrossThreadsAndResumes(c.dir, xml, outputs, {9L, 15L});
  for (std::size_t k = 1; k < runs.size(); ++k) EXPECT_EQ(runs.front(), runs[k]) << (k == 1 ? "2 threads" : "resume");
  runXml(c.dir, inputsXml(c.inputs, kSmallSchedule));  // and the features change the run
  EXPECT_NE(runs.front(), outputs());
}

TEST(LandmarkRun, FeaAttributesAndPointDataGiveTheSameRun) {
  const std::string dir = freshDirectory("lm-fea");
  // mesh domains with a point-data array "height" (z, float32-exact), and the same values as .fea files
  std::vector<std::string> inputs;
  std::string files;
  for (int k = 0; k < 3; ++k) {
    TriangleMesh m = pssm::testing::icosphere(12, kRadius + k);
    Eigen::MatrixXd z(m.numVertices(), 1);
    for (int v = 0; v < m.numVertices(); ++v) z(v, 0) = double(float(m.V(v, 2)));
    m.pointData["height"] = z;
    inputs.push_back(dir + "/sphere" + std::to_string(k) + ".vtk");
    writeMesh(inputs.back(), m);
    const TriangleMesh back = readMesh(inputs.back());
    ASSERT_EQ(back.pointData.count("height"), 1u);
    const std::string f = dir + "/z" + std::to_string(k) + ".fea";
    std::ofstream o(f, std::ios::binary);
    const std::uint32_t n = std::uint32_t(back.numVertices());
    o.write(reinterpret_cast<const char*>(&n), 4);
    for (int v = 0; v < back.numVertices(); ++v) {
      const float value = float(back.pointData.at("height")(v, 0));
      o.write(reinterpret_cast<const char*>(&value), 4);
    }
    files += fs::path(f).filename().string() + " ";
  }
  const std::string attrs = "<domain_type>mesh</domain_type>\n<mesh_based_attributes>1</mesh_based_attributes>\n"
                            "<use_xyz>1</use_xyz>\n<attributes_per_domain>1</attributes_per_domain>\n"
                            "<attribute_scales>1 1 1 2</attribute_scales>\n";
  const RunSummary fea = runXml(dir, inputsXml(inputs, kSmallSchedule + attrs + "<attribute_files>" + files +
                                                           "</attribute_files>\n"));
  const std::string a = readFileBytes(fea.localFiles[1]);
  runXml(dir, inputsXml(inputs, kSmallSchedule + attrs + "<attribute_point_data>height</attribute_point_data>\n"));
  EXPECT_EQ(readFileBytes(fea.localFiles[1]), a);  // the same values from either source: the same run
  // and the attribute changes the run
  runXml(dir, inputsXml(inputs, kSmallSchedule + "<domain_type>mesh</domain_type>\n<mesh_based_attributes>1"
                                                 "</mesh_based_attributes>\n<use_xyz>1</use_xyz>\n"
                                                 "<attribute_scales>1 1 1</attribute_scales>\n"));
  EXPECT_NE(readFileBytes(fea.localFiles[1]), a);
  // a .fea of another length names the file
  std::ofstream(dir + "/z2.fea", std::ios::binary) << std::string("\x02\0\0\0\0\0\x80\x3f\0\0\0\x40", 12);
  try {
    runXml(dir, inputsXml(inputs, kSmallSchedule + attrs + "<attribute_files>" + files + "</attribute_files>\n"));
    FAIL() << "short .fea accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.issues().front().format(), dir + "/z2.fea: 2 values but the mesh of " + inputs[2] + " has " +
                                               std::to_string(pssm::testing::icosphere(12, 1.0).numVertices()) +
                                               " vertices");
  }
}

TEST(LandmarkRun, ImageDomainsTakeFeaAttributesOnTheirMeshFiles) {
  const Cohort c = cohort("lm-image-fea", false);
  std::string meshes, files;
  for (int k = 0; k < 3; ++k) {
    const TriangleMesh m = pssm::testing::icosphere(10, kRadius);
    writeMesh(c.dir + "/m" + std::to_string(k) + ".ply", m);
    meshes += "m" + std::to_string(k) + ".ply ";
    std::ofstream o(c.dir + "/a" + std::to_string(k) + ".fea", std::ios::binary);
    const std::uint32_t n = std::uint32_t(m.numVertices());
    o.write(reinterpret_cast<const char*>(&n), 4);
    for (int v = 0; v < m.numVertices(); ++v) {
      const float a = float(m.V(v, 0) * (1 + 0.1 * k));
      o.write(reinterpret_cast<const char*>(&a), 4);
    }
    files += "a" + std::to_string(k) + ".fea ";
  }
  const std::string attrs = "<mesh_based_attributes>1</mesh_based_attributes>\n<use_xyz>1</use_xyz>\n"
                            "<attributes_per_domain>1</attributes_per_domain>\n<attribute_scales>1 1 1 1</attribute_scales>\n";
  try {  // an image domain has no vertices of its own for the values
    runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + attrs + "<attribute_files>" + files + "</attribute_files>\n"));
    FAIL() << "attributes without mesh_files accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("per-vertex attributes on an image domain need <mesh_files>"), std::string::npos)
        << e.what();
  }
  const RunSummary s = runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + attrs + "<attribute_files>" + files +
                                                            "</attribute_files>\n<mesh_files>" + meshes + "</mesh_files>\n"));
  ASSERT_EQ(s.surfaceFeatures.size(), 3u);
  EXPECT_EQ(s.surfaceFeatures[0].attributes, 1);
  EXPECT_EQ(s.surfaceFeatures[0].vertices, pssm::testing::icosphere(10, 1.0).numVertices());
}

TEST(LandmarkRun, WithNormalsAndPositionsAsAttributesEachWithItsScale) {
  const Cohort c = cohort("lm-normals", true);
  const std::string attrs = "<mesh_based_attributes>1</mesh_based_attributes>\n<use_xyz>1</use_xyz>\n"
                            "<use_normals>1</use_normals>\n<attribute_scales>1 1 1 10 10 10</attribute_scales>\n";
  runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + attrs));
  const std::string without = readFileBytes(c.dir + "/out/sphere1_local.particles");
  const RunSummary s = runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + attrs + landmarkTags(c) +
                                                            "<geodesic_landmark_scale>3</geodesic_landmark_scale>\n"));
  EXPECT_EQ(s.surfaceFeatures.size(), 3u);
  EXPECT_NE(readFileBytes(c.dir + "/out/sphere1_local.particles"), without);
  runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + attrs + landmarkTags(c) +
                                        "<geodesic_landmark_scale>0</geodesic_landmark_scale>\n"));
  // scale 0: constant feature rows change no entropy, so the run is the attributes' own
  EXPECT_EQ(readFileBytes(c.dir + "/out/sphere1_local.particles"), without);
}

TEST(LandmarkRun, WithGeodesicInteractionsTheFeaturesShareTheGeodesicSurface) {
  const Cohort c = cohort("lm-geo", true);
  const RunSummary s = runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + landmarkTags(c) +
                                                            "<geodesics_enabled>1</geodesics_enabled>\n"));
  ASSERT_EQ(s.surfaceFeatures.size(), 3u);
  ASSERT_EQ(s.geodesics.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(s.surfaceFeatures[std::size_t(k)].vertices, s.geodesics[std::size_t(k)].vertices);
  EXPECT_GT(s.finalIntrinsicUpdates, 0);
}

TEST(LandmarkRun, TwoDimensionalDomainsAreRefused) {
  const std::string dir = freshDirectory("lm-2d");
  const std::string f = dir + "/circle.nrrd";
  writeAnalyticDT<2>(f, 32, 1.0, [](const PointD<2>& x) { return x.norm() - 8.0; });
  std::ofstream(dir + "/l.particles") << "8 0 0\n";
  try {
    runXml(dir, inputsXml({f}, kSmallSchedule + "<use_geodesic_landmark_features>1</use_geodesic_landmark_features>\n"
                                                "<landmark_files>l.particles</landmark_files>\n"));
    FAIL() << "2D landmark features accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("geodesic landmark and per-vertex attribute features need 3D domains"),
              std::string::npos)
        << e.what();
  }
}

TEST(LandmarkRun, BadLandmarkFilesStopBeforeAnyOutput) {
  const Cohort c = cohort("lm-bad", true);
  std::ofstream(c.landmarks[2]) << "label,x,y,z\neast,8,0,0\nnorth,0,8,0\ntop,0,nan,8\n";
  try {
    runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + landmarkTags(c)));
    FAIL() << "NaN accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.issues().front().format(), c.landmarks[2] + ":4: non-finite coordinate 'nan'");
  }
  EXPECT_FALSE(fs::exists(c.dir + "/out/sphere0_local.particles"));
  std::ofstream(c.landmarks[2]) << "label,x,y,z\neast,8,0,0\nnorth,0,8,0\n";
  try {
    runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + landmarkTags(c)));
    FAIL() << "missing label accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.issues().front().format(), c.landmarks[2] + ": no landmark 'top' (" + c.landmarks[0] + " has it on line 4)");
  }
  try {
    runXml(c.dir, inputsXml(c.inputs, kSmallSchedule + "<use_geodesic_landmark_features>1</use_geodesic_landmark_features>\n"
                                                       "<landmark_files>lm0.csv lm1.csv</landmark_files>\n"));
    FAIL() << "wrong file count accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("<landmark_files> has 2 files but <inputs> has 3 (one per shape and domain)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(c.dir + "/out/sphere0_local.particles"));
}
