// pssm-optimize on mesh domains (issue 12, item 1): the reference's open-mesh case (hemisphere.xml,
// unchanged: largest eigenvalue < 100), a mesh cohort against the same cohort as distance
// transforms, image and mesh domains mixed in one shape, byte-identical outputs for 1 and 2
// threads, resume, and bad meshes / 2D refused with exit 2 naming the file.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "MeshShapes.h"
#include "OptimizeTestSupport.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Threads.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {
const std::string kData = std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks";

Vector3 radiiOf(int i) { return Vector3(8.0 + 1.0 * i, 7.0, 6.0 + 0.5 * (i % 2)); }

/// The ellipsoid of radiiOf(i) as a mesh: an icosphere's vertices scaled per axis.
std::string writeEllipsoidMesh(const std::string& dir, int i, const std::string& ext = ".ply") {
  TriangleMesh m = pssm::testing::icosphere(14, 1.0);
  const Vector3 r = radiiOf(i);
  for (int v = 0; v < m.numVertices(); ++v) m.V.row(v) = m.V.row(v).cwiseProduct(r.transpose());
  const std::string f = dir + "/mell" + std::to_string(i) + ext;
  writeMesh(f, m);
  return f;
}

std::string writeEllipsoidDT(const std::string& dir, int i) {
  const std::string f = dir + "/ell" + std::to_string(i) + ".nrrd";
  const Vector3 r = radiiOf(i);
  writeAnalyticDT<3>(f, 32, 1.0, [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
  return f;
}


const std::string kCohort =
    "<number_of_particles>128</number_of_particles>\n<iterations_per_split>100</iterations_per_split>\n"
    "<optimization_iterations>300</optimization_iterations>\n<starting_regularization>10</starting_regularization>\n"
    "<ending_regularization>1</ending_regularization>\n<procrustes_scaling>0</procrustes_scaling>\n"
    "<save_init_splits>0</save_init_splits>\n";

/// Worst distance of the particles of `file` from the mesh.
double worstDistanceFromMesh(const MeshSurfaceDomain& dom, const std::string& file) {
  const PointMatrix p = readParticles(file);
  double worst = 0;
  for (Eigen::Index k = 0; k < p.rows(); ++k) worst = std::max(worst, dom.locate(p.row(k).transpose()).distance);
  return worst;
}
}  // namespace

TEST(MeshDomainRun, ReferenceHemisphereXmlLargestEigenvalueBelow100) {
  const std::string dir = freshDirectory("hemisphere");
  for (const char* f : {"hemisphere.xml", "hemisphere00.ply", "hemisphere01.ply"})
    fs::copy_file(kData + "/hemisphere/" + f, dir + "/" + f);
  const auto t0 = std::chrono::steady_clock::now();
  const RunSummary s = runParameterFile(dir + "/hemisphere.xml");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(s.worldFiles.size(), 2u);
  const Vector ev = pcaEigenvalues(s.worldFiles);
  double nearest = 1e300, worst = 0;
  for (int i = 0; i < 2; ++i) {
    const MeshSurfaceDomain dom(dir + "/hemisphere0" + std::to_string(i) + ".ply");
    EXPECT_GT(dom.boundaryEdgeCount(), 0);
    worst = std::max(worst, worstDistanceFromMesh(dom, s.localFiles[std::size_t(i)]));
    const PointMatrix p = readParticles(s.localFiles[std::size_t(i)]);
    EXPECT_EQ(p.rows(), 32);
    for (Eigen::Index k = 0; k < p.rows(); ++k) nearest = std::min(nearest, dom.distanceToBoundary(p.row(k).transpose()));
  }
  std::cout << "[measure] hemisphere.xml: largest PCA eigenvalue " << ev[0] << " (reference bar 100); worst "
            << "distance from the mesh " << worst << "; nearest particle to the rim " << nearest << "; " << seconds
            << " s\n";
  EXPECT_LT(ev[0], 100.0);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(nearest, 0.0);
}

TEST(MeshDomainRun, MeshCohortHasTheImageCohortsModeVariance) {
  const std::string dir = freshDirectory("mesh-vs-image");
  fs::create_directories(dir + "/m");
  fs::create_directories(dir + "/i");
  std::vector<std::string> meshes, images;
  for (int i = 0; i < 4; ++i) {
    meshes.push_back(writeEllipsoidMesh(dir + "/m", i));
    images.push_back(writeEllipsoidDT(dir + "/i", i));
  }
  auto timed = [](const std::string& d, const std::string& xml, double& seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    RunSummary s = runXml(d, xml);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  };
  double tm = 0, ti = 0;
  const RunSummary sm = timed(dir + "/m", inputsXml(meshes, kCohort + "<domain_type>mesh</domain_type>\n"), tm);
  const RunSummary si = timed(dir + "/i", inputsXml(images, kCohort), ti);
  const Vector em = pcaEigenvalues(sm.worldFiles), ei = pcaEigenvalues(si.worldFiles);
  std::cout << "[measure] 4 ellipsoids, 128 particles: eigenvalues mesh " << em.head(3).transpose() << " (" << tm
            << " s), image " << ei.head(3).transpose() << " (" << ti << " s)\n";
  // The cohort varies along x (radius 8..11): one dominant mode, the same on both.
  EXPECT_GT(em[0], 0.8 * ei[0]);
  EXPECT_LT(em[0], 1.25 * ei[0]);
  EXPECT_LT(em[1], 0.2 * em[0]);
  for (int i = 0; i < 4; ++i) {
    const MeshSurfaceDomain dom(meshes[std::size_t(i)]);
    EXPECT_LT(worstDistanceFromMesh(dom, sm.localFiles[std::size_t(i)]), 1e-9);
  }
}

TEST(MeshDomainRun, ImageAndMeshDomainsMixInOneShape) {
  const std::string dir = freshDirectory("mixed");
  std::vector<std::string> inputs;
  for (int i = 0; i < 3; ++i) {
    inputs.push_back(writeEllipsoidDT(dir, i));    // domain 0: an image
    inputs.push_back(writeEllipsoidMesh(dir, i));  // domain 1: a mesh (decided by .ply)
  }
  const std::string xml = inputsXml(inputs, "<domains_per_shape>2</domains_per_shape>\n"
                                         "<number_of_particles>32 64</number_of_particles>\n"
                                         "<iterations_per_split>20</iterations_per_split>\n"
                                         "<optimization_iterations>40</optimization_iterations>\n"
                                         "<save_init_splits>0</save_init_splits>\n");
  const RunSummary s = runXml(dir, xml);
  ASSERT_EQ(s.localFiles.size(), 6u);
  for (int i = 0; i < 3; ++i) {
    const PointMatrix img = readParticles(s.localFiles[std::size_t(2 * i)]);
    EXPECT_EQ(img.rows(), 32);
    for (Eigen::Index k = 0; k < img.rows(); ++k)
      EXPECT_LT(std::abs(ellipsoidDistance(img.row(k).transpose(), radiiOf(i))), 0.05);
    const MeshSurfaceDomain dom(inputs[std::size_t(2 * i + 1)]);
    EXPECT_EQ(readParticles(s.localFiles[std::size_t(2 * i + 1)]).rows(), 64);
    EXPECT_LT(worstDistanceFromMesh(dom, s.localFiles[std::size_t(2 * i + 1)]), 1e-9);
  }
}

TEST(MeshDomainRun, ByteIdenticalForOneAndTwoThreadsAndResumeIsTheSame) {
  const std::string dir = freshDirectory("mesh-threads");
  std::vector<std::string> inputs;
  for (int i = 0; i < 3; ++i) inputs.push_back(writeEllipsoidMesh(dir, i, i == 1 ? ".vtk" : ".ply"));
  const std::string xml = inputsXml(inputs, kSmallSchedule + "<domain_type>mesh</domain_type>\n");
  auto outputs = [&] {
    std::vector<std::string> out;
    for (int i = 0; i < 3; ++i)
      for (const char* kind : {"_local.particles", "_world.particles"})
        out.push_back(readFileBytes(dir + "/out/mell" + std::to_string(i) + kind));
    out.push_back(readFileBytes(dir + "/out/energy.csv"));
    out.push_back(readFileBytes(dir + "/out/transform"));
    return out;
  };
  const auto runs = outputsAcrossThreadsAndResumes(dir, xml, outputs, {20L, 45L});
  const auto& one = runs.front();
  for (std::size_t k = 1; k < runs.size(); ++k) EXPECT_EQ(one, runs[k]) << (k == 1 ? "2 threads" : "resume");
}

TEST(MeshDomainCli, NonManifoldMeshAnd2DExitWith2NamingTheFile) {
  const std::string dir = freshDirectory("mesh-cli");
  // A square of two triangles plus a third triangle on its diagonal: a non-manifold edge.
  std::ofstream(dir + "/bad.off") << "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n3 0 1 2\n3 0 2 3\n3 0 2 4\n";
  const std::string good = writeEllipsoidMesh(dir, 0);
  std::ofstream(dir + "/p.xml") << inputsXml({good, dir + "/bad.off"}, kSmallSchedule + "<domain_type>mesh</domain_type>\n");
  const std::string cmd = std::string(PSSM_TOOL_DIR) + "/pssm-optimize --quiet " + dir + "/p.xml 2> " + dir + "/err.txt";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = readFileBytes(dir + "/err.txt");
  EXPECT_NE(err.find(dir + "/bad.off: non-manifold edge"), std::string::npos) << err;
  // 2D: a 2D image first makes the run 2D; a mesh in it is refused by name.
  writeAnalyticDT<2>(dir + "/disc.nrrd", 32, 1.0, [](const PointD<2>& x) { return x.norm() - 8.0; });
  try {
    runXml(dir, inputsXml({dir + "/disc.nrrd", good}, kSmallSchedule));
    FAIL() << "a mesh in a 2D run was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(good + ": a mesh domain is a 3D triangle mesh"), std::string::npos) << e.what();
  }
}
