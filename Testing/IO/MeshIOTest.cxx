// Mesh IO round trips through every supported format; point-data arrays survive .vtk/.vtp.
#include "pssm/IO/MeshIO.h"

#include <cmath>

#include <gtest/gtest.h>

#include "TempDir.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

using test::TempDir;

namespace {

// An octahedron with awkward coordinates and two point-data arrays.
TriangleMesh octahedron() {
  TriangleMesh m;
  m.V.resize(6, 3);
  const double s = 1.2345678901234567;
  m.V << s, 0, 0, -s, 0, 0, 0, s * 0.7, 0, 0, -s * 0.7, 0, 0.1, 0.2, s * 1.3, -0.3, 0.1, -s * 1.3;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  Eigen::MatrixXd dist(6, 1), normals(6, 3);
  for (int i = 0; i < 6; ++i) {
    dist(i, 0) = 0.1 * i - 1.0 / 3.0;
    normals.row(i) = m.V.row(i).normalized();
  }
  m.pointData["distance"] = dist;
  m.pointData["Normals"] = normals;
  return m;
}

// Same triangles in the same order, each corner at the same place (vertex numbering may differ,
// e.g. STL stores corners per triangle and the reader merges them).
void expectSameTriangles(const TriangleMesh& a, const TriangleMesh& b, double tol, const std::string& what) {
  ASSERT_EQ(a.numFaces(), b.numFaces()) << what;
  EXPECT_EQ(a.numVertices(), b.numVertices()) << what;
  double worst = 0;
  for (int f = 0; f < a.numFaces(); ++f)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, (a.V.row(a.F(f, c)) - b.V.row(b.F(f, c))).cwiseAbs().maxCoeff());
  EXPECT_LE(worst, tol) << what;
}

}  // namespace

TEST(MeshIO, ExactFormatsKeepVerticesFacesAndArrays) {
  TempDir dir;
  const TriangleMesh m = octahedron();
  for (const char* ext : {".vtk", ".vtp"}) {
    const std::string f = dir.file(std::string("m") + ext);
    writeMesh(f, m);
    TriangleMesh r = readMesh(f);
    EXPECT_EQ(r.V, m.V) << ext;
    EXPECT_EQ(r.F, m.F) << ext;
    ASSERT_EQ(r.pointData.size(), 2u) << ext;
    EXPECT_EQ(r.pointData.at("distance"), m.pointData.at("distance")) << ext;
    EXPECT_EQ(r.pointData.at("Normals"), m.pointData.at("Normals")) << ext;
  }
}

TEST(MeshIO, OffKeepsFullPrecision) {
  TempDir dir;
  const TriangleMesh m = octahedron();
  writeMesh(dir.file("m.off"), m);
  TriangleMesh r = readMesh(dir.file("m.off"));
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.F, m.F);
  EXPECT_TRUE(r.pointData.empty());  // OFF holds no arrays
}

TEST(MeshIO, SinglePrecisionFormatsKeepGeometry) {
  TempDir dir;
  const TriangleMesh m = octahedron();
  for (const char* ext : {".ply", ".stl", ".obj"}) {
    const std::string f = dir.file(std::string("m") + ext);
    writeMesh(f, m);
    expectSameTriangles(m, readMesh(f), 1e-6, ext);
  }
}

TEST(MeshIO, WritesLeaveNoTemporaries) {
  TempDir dir;
  const TriangleMesh m = octahedron();
  for (const char* ext : {".vtk", ".vtp", ".ply", ".stl", ".obj", ".off"}) writeMesh(dir.file(std::string("m") + ext), m);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"m.obj", "m.off", "m.ply", "m.stl", "m.vtk", "m.vtp"}));
}

TEST(MeshIO, PolygonsAreTriangulated) {
  TempDir dir;
  const std::string f = dir.write("quad.off", "OFF\n# a unit square\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  TriangleMesh m = readMesh(f);
  EXPECT_EQ(m.numVertices(), 4);
  EXPECT_EQ(m.numFaces(), 2);
  const std::string o = dir.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  EXPECT_EQ(readMesh(o).numFaces(), 2);
}

TEST(MeshIO, OffVariantsAccepted) {
  TempDir dir;
  // counts on the header line, colours after the indices
  TriangleMesh m = readMesh(dir.write("c.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n"));
  EXPECT_EQ(m.numFaces(), 1);
  EXPECT_EQ(m.V(1, 0), 1.0);
}

TEST(MeshIO, MalformedOffNamesLine) {
  TempDir dir;
  struct Case {
    const char* text;
    int line;
    const char* message;
  };
  const Case cases[] = {
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n", 5, "bad coordinate 'x'"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", 6, "face index '7' out of range"},
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 6, "unexpected end of file, expected a face"},
      {"OFF\nthree 1 0\n", 2, "bad vertex/face counts"},
      {"PLY\n3 1 0\n", 1, "not an OFF file (no OFF header)"},
      {"OFF\n3 1 0\n0 0\n", 3, "vertex needs 3 coordinates"},
  };
  for (const auto& c : cases) {
    const std::string f = dir.write("bad.off", c.text);
    try {
      readMesh(f);
      ADD_FAILURE() << c.text;
    } catch (const ParseError& e) {
      EXPECT_EQ(std::string(e.what()), f + ":" + std::to_string(c.line) + ": " + c.message);
    }
  }
}

TEST(MeshIO, ErrorsNameTheFile) {
  TempDir dir;
  EXPECT_THROW(readMesh(dir.file("none.ply")), IOError);
  try {
    readMesh(dir.write("m.xyz", "1 2 3\n"));
    FAIL();
  } catch (const IOError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.file("m.xyz") + ": unknown mesh format '.xyz' (supported: .vtk .vtp .ply .stl .obj .off)");
  }
  EXPECT_THROW(writeMesh(dir.file("out.xyz"), octahedron()), IOError);
  EXPECT_THROW(readMesh(dir.write("points.off", "OFF\n1 0 0\n0 0 0\n")), InvalidArgument);  // no triangles
  TriangleMesh bad = octahedron();
  bad.pointData["short"] = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_THROW(writeMesh(dir.file("bad.vtk"), bad), InvalidArgument);
  dir.write("garbage.vtk", "not a vtk file\n");
  EXPECT_THROW(readMesh(dir.file("garbage.vtk")), IOError);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"garbage.vtk", "m.xyz", "points.off"}));
}

// Issue 15: VTK's PLY reader aborted the process on these; now each is a ParseError or IOError
// naming the file (and the line, for ASCII), from readMesh and from checkMeshFile (--validate).
namespace {
const std::string kPlyHeader = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

void expectMeshRefused(const std::string& path, const std::string& fragment) {
  for (int pass = 0; pass < 2; ++pass) {
    try {
      if (pass == 0) readMesh(path);
      else checkMeshFile(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
}
}  // namespace

TEST(MeshIO, MalformedAsciiPlyNamesFileAndLine) {
  TempDir dir;
  struct Case {
    const char* body;
    const char* message;
  };
  const Case cases[] = {
      {"0 0 0\n1 0 nan-ish\n0 1 0\n3 0 1 2\n", ":11: element 'vertex' property 'z': 'nan-ish' is not a finite number"},
      {"0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n",
       ":12: truncated PLY file: element 'face' 0 of 1 (declared on line 7) is missing"},
      {"0 0 0 5\n1 0 0\n0 1 0\n3 0 1 2\n", ":10: element 'vertex' has 4 values, expected 3"},
      {"0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", ":13: element 'face': vertex index 9 out of range (the file has 3 vertices)"},
  };
  for (const auto& c : cases) {
    const std::string f = dir.write("a.ply", kPlyHeader + c.body);
    expectMeshRefused(f, f + c.message);
  }
}

TEST(MeshIO, BinaryPlyTruncatedInTheFaces) {
  TempDir dir;
  std::string body(36, '\0');  // three vertices at the origin
  body += std::string("\3\0\0\0\0\1\0", 7);  // a face of 3 indices, cut in its second
  std::string header = kPlyHeader;
  header.replace(header.find("ascii"), 5, "binary_little_endian");
  const std::string f = dir.write("b.ply", header + body);
  expectMeshRefused(f, f + ": truncated PLY file: element 'face' 0 of 1 (declared on line 7) ends past the end of the file");
}

TEST(MeshIO, WrittenBinaryPlyPassesTheCheckAndReadsBack) {
  TempDir dir;
  TriangleMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 1, 3;
  writeMesh(dir.file("m.ply"), m);
  EXPECT_NO_THROW(checkMeshFile(dir.file("m.ply")));
  EXPECT_EQ(readMesh(dir.file("m.ply")).numFaces(), 2);
}

TEST(MeshIO, OffCountsBeyondTheFileAreRefusedBeforeAllocating) {
  TempDir dir;
  const std::string f = dir.write("h.off", "OFF\n2000000000 1 0\n0 0 0\n");
  expectMeshRefused(f, f + ":3: unexpected end of file, expected a vertex");
}

TEST(MeshIO, MeshWhoseFacesAreAllDegenerateIsRefused) {
  TempDir dir;
  const std::string f = dir.write("d.off", "OFF\n3 2 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n3 0 0 1\n");
  expectMeshRefused(f, f + ": all 2 faces of the mesh are degenerate (zero area or a repeated vertex)");
  // one good face is enough
  const std::string g = dir.write("g.off", "OFF\n4 2 0\n0 0 0\n1 1 1\n2 2 2\n0 1 0\n3 0 1 2\n3 0 1 3\n");
  EXPECT_EQ(readMesh(g).numFaces(), 2);
}

}  // namespace pssm
