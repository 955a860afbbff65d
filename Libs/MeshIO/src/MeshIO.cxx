#include "pssm/IO/MeshIO.h"

#include <Eigen/Geometry>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkOBJWriter.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkPolyDataWriter.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <array>
#include <tuple>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/Parameters.h"
#include "pssm/IO/VtkMesh.h"
#include "PlyCheck.h"

namespace fs = std::filesystem;

namespace pssm {

static std::string lowerExt(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

// ---- OFF (ParticleSSM's own reader: VTK has none) --------------------------------------------

static TriangleMesh readOff(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot read mesh");
  std::vector<std::pair<int, std::string>> lines;  // non-comment, non-empty lines with numbers
  std::string l;
  int no = 0;
  while (std::getline(in, l)) {
    ++no;
    auto h = l.find('#');
    if (h != std::string::npos) l = l.substr(0, h);
    if (l.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines.emplace_back(no, l);
  }
  size_t k = 0;
  auto next = [&](const char* what) -> std::pair<int, std::vector<std::string>> {
    if (k >= lines.size()) throw ParseError(path, no, "", std::string("unexpected end of file, expected ") + what);
    std::istringstream s(lines[k].second);
    std::vector<std::string> toks;
    std::string t;
    while (s >> t) toks.push_back(t);
    return {lines[k++].first, toks};
  };
  auto [hl, head] = next("OFF header");
  if (head.empty() || head[0].rfind("OFF", 0) != 0) throw ParseError(path, hl, "", "not an OFF file (no OFF header)");
  head.erase(head.begin());
  int counterLine = hl;
  if (head.empty()) std::tie(counterLine, head) = next("vertex and face counts");
  long long nv, nf;
  if (head.size() < 2 || !parseIntStrict(head[0], nv) || !parseIntStrict(head[1], nf) || nv < 0 || nf < 0)
    throw ParseError(path, counterLine, "", "bad vertex/face counts");
  // Every vertex takes a line of its own: never allocate for more vertices than the file has
  // lines left (a header declaring 2e9 ends in "unexpected end of file" at the last line).
  const long long left = static_cast<long long>(lines.size() - k);
  TriangleMesh m;
  m.V.resize(std::min(nv, left), 3);
  for (long long i = 0; i < nv; ++i) {
    auto [ln, t] = next("a vertex");
    if (t.size() < 3) throw ParseError(path, ln, "", "vertex needs 3 coordinates");
    for (int d = 0; d < 3; ++d)
      if (!parseDoubleStrict(t[d], m.V(i, d))) throw ParseError(path, ln, "", "bad coordinate '" + t[d] + "'");
  }
  std::vector<std::array<int, 3>> tris;
  for (long long i = 0; i < nf; ++i) {
    auto [ln, t] = next("a face");
    long long c;
    if (t.empty() || !parseIntStrict(t[0], c) || c < 3 || (long long)t.size() < c + 1)
      throw ParseError(path, ln, "", "bad face");
    std::vector<int> idx(c);
    for (long long j = 0; j < c; ++j) {
      long long v;
      if (!parseIntStrict(t[j + 1], v) || v < 0 || v >= nv)
        throw ParseError(path, ln, "", "face index '" + t[j + 1] + "' out of range");
      idx[j] = int(v);
    }
    for (long long j = 1; j + 1 < c; ++j) tris.push_back({idx[0], idx[j], idx[j + 1]});
  }
  m.F.resize(tris.size(), 3);
  for (size_t i = 0; i < tris.size(); ++i)
    for (int d = 0; d < 3; ++d) m.F(i, d) = tris[i][d];
  return m;
}

static void writeOff(std::ostream& o, const TriangleMesh& m) {
  o << "OFF\n" << m.numVertices() << " " << m.numFaces() << " 0\n";
  for (int i = 0; i < m.numVertices(); ++i)
    o << formatDouble(m.V(i, 0)) << " " << formatDouble(m.V(i, 1)) << " " << formatDouble(m.V(i, 2)) << "\n";
  for (int i = 0; i < m.numFaces(); ++i) o << "3 " << m.F(i, 0) << " " << m.F(i, 1) << " " << m.F(i, 2) << "\n";
}

// ---- VTK ----------------------------------------------------------------------------------------

template <class R>
static vtkSmartPointer<vtkPolyData> readWith(const std::string& path) {
  auto r = vtkSmartPointer<R>::New();
  r->SetFileName(path.c_str());
  r->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(r->GetOutput());
  return out;
}

vtkSmartPointer<vtkPolyData> readVtkPolyData(const std::string& path) {
  const std::string ext = lowerExt(path);
  vtkSmartPointer<vtkPolyData> pd;
  if (ext == ".vtk") {
    auto r = vtkSmartPointer<vtkPolyDataReader>::New();
    r->SetFileName(path.c_str());
    if (!r->IsFilePolyData()) throw IOError(path + ": not a legacy VTK polydata file");
    r->Update();
    pd = r->GetOutput();
  } else if (ext == ".vtp") {
    pd = readWith<vtkXMLPolyDataReader>(path);
  } else if (ext == ".ply") {
    detail::checkPlyFile(path);  // VTK's reader aborts on truncated or malformed bodies
    pd = readWith<vtkPLYReader>(path);
  } else if (ext == ".stl") {
    pd = readWith<vtkSTLReader>(path);
  } else if (ext == ".obj") {
    pd = readWith<vtkOBJReader>(path);
  } else {
    throw IOError(path + ": unknown mesh format '" + ext + "' (supported: .vtk .vtp .ply .stl .obj .off)");
  }
  return pd;
}

TriangleMesh readMesh(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IOError(path + ": mesh file does not exist");
  if (!fs::is_regular_file(path, ec)) throw IOError(path + ": mesh file is not a regular file");
  const std::string ext = lowerExt(path);
  TriangleMesh m;
  if (ext == ".off") {
    m = readOff(path);
  } else {
    vtkSmartPointer<vtkPolyData> pd = readVtkPolyData(path);
    if (!pd || pd->GetNumberOfPoints() == 0) throw IOError(path + ": cannot read mesh (no points)");
    m = fromVtkPolyData(pd);
  }
  if (m.numFaces() == 0) throw InvalidArgument(path + ": mesh has no triangles");
  if (!m.V.allFinite()) throw InvalidArgument(path + ": mesh has non-finite vertex coordinates");
  // squared distances between such vertices overflow to inf (vertices at +-1e308 were merged)
  constexpr double kMaxCoordinate = 1e150;
  if (m.V.cwiseAbs().maxCoeff() > kMaxCoordinate)
    throw InvalidArgument(path + ": vertex coordinate " + formatDouble(m.V.cwiseAbs().maxCoeff()) +
                          " is beyond +-1e150 (squared distances between vertices would overflow)");
  ensureSomeFaceIsNotDegenerate(m, path);
  return m;
}

void ensureSomeFaceIsNotDegenerate(const TriangleMesh& m, const std::string& path) {
  for (int f = 0; f < m.numFaces(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d e1 = m.V.row(b) - m.V.row(a), e2 = m.V.row(c) - m.V.row(a);
    // zero area up to rounding: the sine of the corner angle below 1e-12
    if (e1.cross(e2).norm() > 1e-12 * e1.norm() * e2.norm()) return;
  }
  throw InvalidArgument(path + ": all " + std::to_string(m.numFaces()) +
                        " faces of the mesh are degenerate (zero area or a repeated vertex)");
}

void checkMeshFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IOError(path + ": mesh file does not exist");
  if (!fs::is_regular_file(path, ec)) throw IOError(path + ": mesh file is not a regular file");
  const std::string ext = lowerExt(path);
  if (ext == ".ply") detail::checkPlyFile(path);
  else if (ext == ".off") (void)readMesh(path);
}

void writeMesh(const std::string& path, const TriangleMesh& mesh) {
  const std::string ext = lowerExt(path);
  if (ext == ".off") {
    writeFileAtomically(path, [&](std::ostream& o) { writeOff(o, mesh); });
    return;
  }
  writeVtkPolyData(path, toVtkPolyData(mesh));
}

void writeVtkPolyData(const std::string& path, vtkPolyData* pd) {
  const std::string ext = lowerExt(path);
  writeViaTemporary(path, [&](const std::string& tmp) {
    int ok = 0;
    if (ext == ".vtk") {
      vtkNew<vtkPolyDataWriter> w;
      w->SetFileName(tmp.c_str());
      w->SetInputData(pd);
      w->SetFileTypeToBinary();
      ok = w->Write();
    } else if (ext == ".vtp") {
      vtkNew<vtkXMLPolyDataWriter> w;
      w->SetFileName(tmp.c_str());
      w->SetInputData(pd);
      ok = w->Write();
    } else if (ext == ".ply") {
      vtkNew<vtkPLYWriter> w;
      w->SetFileName(tmp.c_str());
      w->SetInputData(pd);
      w->SetFileTypeToBinary();
      ok = w->Write();
    } else if (ext == ".stl") {
      vtkNew<vtkSTLWriter> w;
      w->SetFileName(tmp.c_str());
      w->SetInputData(pd);
      w->SetFileTypeToBinary();
      ok = w->Write();
    } else if (ext == ".obj") {
      vtkNew<vtkOBJWriter> w;
      w->SetFileName(tmp.c_str());
      w->SetInputData(pd);
      ok = w->Write();
    } else {
      throw IOError(path + ": unknown mesh format '" + ext + "' (supported: .vtk .vtp .ply .stl .obj .off)");
    }
    if (!ok) throw IOError(path + ": cannot write mesh");
  });
}

}  // namespace pssm
