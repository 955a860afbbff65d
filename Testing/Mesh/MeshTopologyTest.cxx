#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/MeshRepair.h"
#include "pssm/Mesh/MeshTopology.h"

namespace pssm {
namespace {

TriangleMesh twoTriangles() {
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 1, 3, 2;
  return m;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(MeshTopology, IcosphereCountsAndClosedness) {
  const TriangleMesh m = testing::icosphere(8);
  MeshTopology t(m);
  EXPECT_EQ(t.numVertices(), 642);
  EXPECT_EQ(t.numFaces(), 1280);
  EXPECT_EQ(t.numEdges(), 1920);
  EXPECT_EQ(t.numVertices() - t.numEdges() + t.numFaces(), 2);  // Euler characteristic of a sphere
  int valenceSum = 0;
  for (int v = 0; v < t.numVertices(); ++v) {
    valenceSum += t.valence(v);
    EXPECT_EQ(t.facesEnd(v) - t.facesBegin(v), t.valence(v));  // closed: as many faces as neighbours
  }
  EXPECT_EQ(valenceSum, 2 * t.numEdges());
  for (int e = 0; e < t.numEdges(); ++e) EXPECT_FALSE(t.isBoundaryEdge(e));
}

TEST(MeshTopology, AdjacencyIsConsistent) {
  const TriangleMesh m = testing::planeGrid(6, 1.0, 0.2, 7);
  MeshTopology t(m);
  int boundary = 0;
  for (int e = 0; e < t.numEdges(); ++e) boundary += t.isBoundaryEdge(e);
  EXPECT_EQ(boundary, 4 * 6);
  for (int f = 0; f < t.numFaces(); ++f) {
    double angleSum = 0;
    for (int k = 0; k < 3; ++k) {
      angleSum += t.cornerAngle(f, k);
      const auto& ev = t.edgeVertices(t.faceEdge(f, k));
      // the edge opposite corner k joins the other two corners
      EXPECT_EQ(std::min(t.face(f)[(k + 1) % 3], t.face(f)[(k + 2) % 3]), ev[0]);
      EXPECT_EQ(std::max(t.face(f)[(k + 1) % 3], t.face(f)[(k + 2) % 3]), ev[1]);
      const int g = t.oppositeFace(f, k);
      if (g >= 0) {
        EXPECT_GE(t.cornerOf(g, ev[0]), 0);
        EXPECT_GE(t.cornerOf(g, ev[1]), 0);
        EXPECT_NE(g, f);
      }
    }
    EXPECT_NEAR(angleSum, M_PI, 1e-12);
  }
  EXPECT_NEAR(t.edgeLength(t.faceEdge(0, 0)), (m.V.row(m.F(0, 1)) - m.V.row(m.F(0, 2))).norm(), 1e-15);
}

TEST(MeshTopology, RejectsBadFacesNamingThem) {
  TriangleMesh m = twoTriangles();
  m.F(1, 1) = 7;
  EXPECT_EQ(messageOf([&] { MeshTopology t(m); }),
            "mesh: face 1 (1, 7, 2) refers to vertex 7, but the mesh has 4 vertices");
  m = twoTriangles();
  m.F(0, 2) = 0;
  EXPECT_EQ(messageOf([&] { MeshTopology t(m); }),
            "mesh: face 0 (0, 1, 0) repeats a vertex (degenerate face; repair the mesh)");
  // a third face on edge (1, 2)
  m = twoTriangles();
  m.V.conservativeResize(5, 3);
  m.V.row(4) << 0.5, 0.5, 1;
  m.F.conservativeResize(3, 3);
  m.F.row(2) << 1, 2, 4;
  EXPECT_EQ(messageOf([&] { MeshTopology t(m); }),
            "mesh: non-manifold edge (1, 2) is shared by faces 0, 1 and 2 (more than two; repair or split the mesh)");
  EXPECT_THROW(repairMesh(m), InvalidArgument);
  const auto issues = validateMesh(m);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0], "edge (1, 2) is non-manifold: shared by 3 faces (0, 1, 2)");
}

TEST(MeshRepair, MergesDuplicatesAndDropsDegenerateFaces) {
  const TriangleMesh clean = testing::icosphere(4);
  // duplicate vertex 5 as a new vertex used by one of its faces; add a zero-area, a repeated-index
  // and a duplicate face
  TriangleMesh m = clean;
  const int n = m.numVertices();
  m.V.conservativeResize(n + 1, 3);
  m.V.row(n) = m.V.row(5);
  int faceOf5 = -1;
  for (int f = 0; f < m.numFaces() && faceOf5 < 0; ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) == 5) { m.F(f, k) = n; faceOf5 = f; break; }
  const int nf = m.numFaces();
  m.F.conservativeResize(nf + 3, 3);
  m.F.row(nf) << 0, 1, 1;                        // repeated index
  m.F.row(nf + 1) = m.F.row(0);                  // duplicate face
  m.F.row(nf + 2) << 0, n, 5;                    // zero area once n merges into 5
  m.pointData["id"] = Eigen::VectorXd::LinSpaced(n + 1, 0, n);
  const auto issues = validateMesh(m);
  EXPECT_NE(std::find(issues.begin(), issues.end(), "vertex " + std::to_string(n) + " duplicates vertex 5"), issues.end());
  EXPECT_NE(std::find(issues.begin(), issues.end(), "face " + std::to_string(nf) + " (0, 1, 1) repeats a vertex"),
            issues.end());
  EXPECT_NE(std::find(issues.begin(), issues.end(), "face " + std::to_string(nf + 1) + " (" + std::to_string(m.F(0, 0)) +
                                                        ", " + std::to_string(m.F(0, 1)) + ", " +
                                                        std::to_string(m.F(0, 2)) + ") duplicates face 0"),
            issues.end());
  MeshRepairReport report;
  const TriangleMesh r = repairMesh(m, {}, &report);
  EXPECT_EQ(report.mergedVertices, 1);
  EXPECT_EQ(report.removedDegenerateFaces, 2);
  EXPECT_EQ(report.removedDuplicateFaces, 1);
  EXPECT_EQ(r.numVertices(), clean.numVertices());
  EXPECT_EQ(r.numFaces(), clean.numFaces());
  EXPECT_TRUE(r.F == clean.F);
  EXPECT_TRUE(r.V == clean.V);
  EXPECT_TRUE(r.pointData.at("id").col(0) == Eigen::VectorXd::LinSpaced(n, 0, n - 1));
  EXPECT_TRUE(validateMesh(r).empty());
  MeshTopology t(r);
  EXPECT_EQ(t.numVertices() - t.numEdges() + t.numFaces(), 2);
}

TEST(MeshRepair, RemovesUnreferencedVerticesOnRequest) {
  TriangleMesh m = twoTriangles();
  m.V.conservativeResize(5, 3);
  m.V.row(4) << 9, 9, 9;
  // vertex 4 is used by no face
  MeshRepairOptions o;
  o.removeUnreferencedVertices = true;
  MeshRepairReport report;
  const TriangleMesh r = repairMesh(m, o, &report);
  EXPECT_EQ(report.removedUnreferencedVertices, 1);
  EXPECT_EQ(r.numVertices(), 4);
  EXPECT_TRUE(r.F == twoTriangles().F);
}

}  // namespace
}  // namespace pssm
