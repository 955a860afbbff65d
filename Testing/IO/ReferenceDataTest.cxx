// Reading the real third-party files in Testing/data/reference: meshes from the reference system and
// CGAL, the reference system's particle files and segmentations.
#include <filesystem>
#include <map>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "TempDir.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"

namespace fs = std::filesystem;

namespace pssm {

namespace {

const std::string kData = PSSM_SHARED_DATA_DIR;

class ReferenceData : public ::testing::Test {
protected:
  void SetUp() override {
    if (!fs::is_directory(kData + "/shapeworks"))
      FAIL() << "reference data not found at " << kData << " (Testing/data/reference in the source tree)";
  }
};

// Euler characteristic V - E + F (2 for a closed genus-0 surface, 1 for a disc).
int euler(const TriangleMesh& m) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < m.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      int a = m.F(f, c), b = m.F(f, (c + 1) % 3);
      edges.emplace(std::min(a, b), std::max(a, b));
    }
  return m.numVertices() - int(edges.size()) + m.numFaces();
}

// Number of edges used by exactly one triangle (0 for a closed surface).
int boundaryEdges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> count;
  for (int f = 0; f < m.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      int a = m.F(f, c), b = m.F(f, (c + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  int n = 0;
  for (const auto& [e, k] : count) n += k == 1;
  return n;
}

void expectValidIndices(const TriangleMesh& m) {
  EXPECT_GE(m.F.minCoeff(), 0);
  EXPECT_LT(m.F.maxCoeff(), m.numVertices());
  EXPECT_TRUE(m.V.allFinite());
}

}  // namespace

TEST_F(ReferenceData, FemurPlyWithExtraPerFaceValues) {
  for (const char* name : {"femur.ply", "m04_L_femur.ply"}) {
    TriangleMesh m = readMesh(kData + "/shapeworks/meshes/" + name);
    EXPECT_EQ(m.numVertices(), 15002) << name;
    EXPECT_EQ(m.numFaces(), 30000) << name;
    expectValidIndices(m);
    EXPECT_EQ(euler(m), 2) << name;  // a closed genus-0 surface
  }
  TriangleMesh m = readMesh(kData + "/shapeworks/meshes/femur.ply");
  EXPECT_NEAR(m.V(0, 0), 95.3253, 1e-4);  // first vertex line "95.3253 -172.501 -737.264"
  EXPECT_NEAR(m.V(0, 2), -737.264, 1e-3);
}

TEST_F(ReferenceData, HemispherePlyIsAnOpenDisc) {
  for (const char* name : {"hemisphere00.ply", "hemisphere01.ply"}) {
    TriangleMesh m = readMesh(kData + "/shapeworks/hemisphere/" + name);
    EXPECT_EQ(m.numVertices(), 1063) << name;
    EXPECT_EQ(m.numFaces(), 1942) << name;
    expectValidIndices(m);
    EXPECT_EQ(euler(m), 1) << name;
    EXPECT_GT(boundaryEdges(m), 0) << name;
  }
  TriangleMesh m = readMesh(kData + "/shapeworks/hemisphere/hemisphere00.ply");
  EXPECT_NEAR(m.V(0, 0), -0.169065, 1e-6);
  EXPECT_NEAR(m.V(0, 2), 4.98973, 1e-5);
}

TEST_F(ReferenceData, LeftAtriumPly) {
  TriangleMesh m = readMesh(kData + "/shapeworks/la/la1.ply");
  EXPECT_EQ(m.numVertices(), 500);
  expectValidIndices(m);
}

TEST_F(ReferenceData, CgalHandOffIsClosedGenusZero) {
  TriangleMesh m = readMesh(kData + "/cgal/hand.off");
  EXPECT_EQ(m.numVertices(), 1197);
  EXPECT_EQ(m.numFaces(), 2390);
  expectValidIndices(m);
  EXPECT_EQ(euler(m), 2);
  EXPECT_EQ(boundaryEdges(m), 0);
  EXPECT_DOUBLE_EQ(m.V(0, 0), 0.0165005);
}

TEST_F(ReferenceData, RealMeshSurvivesOurFormats) {
  test::TempDir dir;
  TriangleMesh m = readMesh(kData + "/cgal/hand.off");
  for (const char* ext : {".vtk", ".vtp", ".off"}) {
    writeMesh(dir.file(std::string("hand") + ext), m);
    TriangleMesh r = readMesh(dir.file(std::string("hand") + ext));
    EXPECT_EQ(r.V, m.V) << ext;
    EXPECT_EQ(r.F, m.F) << ext;
  }
}

TEST_F(ReferenceData, ReferenceParticleFiles) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(kData + "/shapeworks/ellipsoid_particles"))
    if (e.path().extension() == ".particles") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 15u);
  auto set = readParticleSet(files, 3);
  for (const auto& P : set) {
    EXPECT_EQ(P.rows(), 128);
    EXPECT_EQ(P.cols(), 3);
  }
  // re-written by us, they read back bitwise identical
  test::TempDir dir;
  writeParticles(dir.file("copy.particles"), set[0]);
  PointMatrix back = readParticles(dir.file("copy.particles"));
  EXPECT_TRUE(back == set[0]);
}

TEST_F(ReferenceData, ReferenceSegmentationGeometry) {
  ImageInfo s = readImageInfo(kData + "/shapeworks/sphere/sphere10.nrrd");
  EXPECT_EQ(s.dimension, 3u);
  EXPECT_EQ(s.size[0], 100u);
  EXPECT_EQ(s.size[2], 100u);
  EXPECT_DOUBLE_EQ(s.spacing[0], 1.0);
  auto torus = readImage<3>(kData + "/shapeworks/torus/torus.00.nrrd");
  EXPECT_EQ(torus->GetLargestPossibleRegion().GetSize()[0], 128u);
  EXPECT_DOUBLE_EQ(torus->GetOrigin()[0], -64.0);
}

// Issue 15: the PLY check run before VTK's reader accepts the reference system's real files.
TEST_F(ReferenceData, PlyFilesPassTheStructuralCheck) {
  for (const char* f : {"shapeworks/hemisphere/hemisphere00.ply", "shapeworks/meshes/femur.ply", "shapeworks/la/la1.ply",
                        "shapeworks/meshes/m04_L_femur.ply"})
    EXPECT_NO_THROW(checkMeshFile(kData + "/" + f)) << f;
}

}  // namespace pssm
