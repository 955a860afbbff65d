#include "pssm/Mesh/MeshRepair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include <Eigen/Geometry>

#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/MeshTopology.h"

namespace pssm {

namespace {

std::string faceName(int f, int a, int b, int c) {
  return "face " + std::to_string(f) + " (" + std::to_string(a) + ", " + std::to_string(b) + ", " +
         std::to_string(c) + ")";
}

double bboxDiagonal(const TriangleMesh& m) {
  if (m.numVertices() == 0) return 0.0;
  return (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
}

double meanFaceEdge(const TriangleMesh& m) {
  double sum = 0;
  long n = 0;
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      if (a < 0 || b < 0 || a >= m.numVertices() || b >= m.numVertices()) continue;
      sum += (m.V.row(a) - m.V.row(b)).norm();
      ++n;
    }
  return n ? sum / n : 0.0;
}

double faceArea(const TriangleMesh& m, int a, int b, int c) {
  const Eigen::Vector3d p = m.V.row(a), q = m.V.row(b), r = m.V.row(c);
  return 0.5 * (q - p).cross(r - p).norm();
}

// Representative of each vertex: the lowest-index vertex within `tol` (grid hashing, 27 cells).
std::vector<int> duplicateRepresentatives(const TriangleMesh& m, double tol) {
  const int n = m.numVertices();
  std::vector<int> rep(n);
  for (int i = 0; i < n; ++i) rep[i] = i;
  if (tol <= 0 || n == 0) {
    // exact duplicates only
    std::map<std::array<double, 3>, int> seen;
    for (int i = 0; i < n; ++i) {
      auto [it, fresh] = seen.emplace(std::array<double, 3>{m.V(i, 0), m.V(i, 1), m.V(i, 2)}, i);
      if (!fresh) rep[i] = it->second;
    }
    return rep;
  }
  auto cellOf = [&](int i, int d) { return static_cast<long long>(std::floor(m.V(i, d) / tol)); };
  auto key = [](long long x, long long y, long long z) {
    return static_cast<unsigned long long>((x * 73856093LL) ^ (y * 19349663LL) ^ (z * 83492791LL));
  };
  std::unordered_multimap<unsigned long long, int> grid;
  grid.reserve(n);
  const double tol2 = tol * tol;
  for (int i = 0; i < n; ++i) {
    const long long cx = cellOf(i, 0), cy = cellOf(i, 1), cz = cellOf(i, 2);
    int best = i;
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto range = grid.equal_range(key(cx + dx, cy + dy, cz + dz));
          for (auto it = range.first; it != range.second; ++it)
            if ((m.V.row(it->second) - m.V.row(i)).squaredNorm() <= tol2) best = std::min(best, rep[it->second]);
        }
    rep[i] = best;
    grid.emplace(key(cx, cy, cz), i);
  }
  return rep;
}

}  // namespace

std::string MeshRepairReport::summary() const {
  return "merged " + std::to_string(mergedVertices) + " duplicate vertices, removed " +
         std::to_string(removedDegenerateFaces) + " degenerate and " + std::to_string(removedDuplicateFaces) +
         " duplicate faces and " + std::to_string(removedUnreferencedVertices) + " unreferenced vertices";
}

std::vector<std::string> validateMesh(const TriangleMesh& mesh, const MeshRepairOptions& options) {
  std::vector<std::string> issues;
  const int n = mesh.numVertices();
  for (int i = 0; i < n; ++i)
    if (!mesh.V.row(i).allFinite()) issues.push_back("vertex " + std::to_string(i) + " has a non-finite coordinate");
  const std::vector<int> rep = duplicateRepresentatives(mesh, options.mergeTolerance * bboxDiagonal(mesh));
  for (int i = 0; i < n; ++i)
    if (rep[i] != i)
      issues.push_back("vertex " + std::to_string(i) + " duplicates vertex " + std::to_string(rep[i]));
  const double areaTol = options.areaTolerance * std::pow(meanFaceEdge(mesh), 2);
  std::map<std::array<int, 3>, int> faceSet;
  std::map<std::array<int, 2>, std::vector<int>> edgeFaces;
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (std::min({a, b, c}) < 0 || std::max({a, b, c}) >= n) {
      issues.push_back(faceName(f, a, b, c) + " refers to a vertex out of range (the mesh has " + std::to_string(n) +
                       " vertices)");
      continue;
    }
    if (a == b || b == c || a == c) {
      issues.push_back(faceName(f, a, b, c) + " repeats a vertex");
      continue;
    }
    if (faceArea(mesh, a, b, c) <= areaTol) issues.push_back(faceName(f, a, b, c) + " has zero area");
    std::array<int, 3> key{a, b, c};
    std::sort(key.begin(), key.end());
    auto [it, fresh] = faceSet.emplace(key, f);
    if (!fresh) issues.push_back(faceName(f, a, b, c) + " duplicates face " + std::to_string(it->second));
    for (int k = 0; k < 3; ++k) {
      int u = mesh.F(f, k), w = mesh.F(f, (k + 1) % 3);
      edgeFaces[{std::min(u, w), std::max(u, w)}].push_back(f);
    }
  }
  for (const auto& [e, fs] : edgeFaces)
    if (fs.size() > 2) {
      std::string list;
      for (size_t i = 0; i < fs.size(); ++i) list += (i ? ", " : "") + std::to_string(fs[i]);
      issues.push_back("edge (" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + ") is non-manifold: shared by " +
                       std::to_string(fs.size()) + " faces (" + list + ")");
    }
  return issues;
}

TriangleMesh repairMesh(const TriangleMesh& mesh, const MeshRepairOptions& options, MeshRepairReport* reportOut) {
  MeshRepairReport report;
  const int n = mesh.numVertices();
  for (int i = 0; i < n; ++i)
    if (!mesh.V.row(i).allFinite())
      throw InvalidArgument("mesh: vertex " + std::to_string(i) + " has a non-finite coordinate");
  const std::vector<int> rep = duplicateRepresentatives(mesh, options.mergeTolerance * bboxDiagonal(mesh));
  for (int i = 0; i < n; ++i) report.mergedVertices += rep[i] != i;

  const double areaTol = options.areaTolerance * std::pow(meanFaceEdge(mesh), 2);
  std::vector<std::array<int, 3>> faces;
  faces.reserve(mesh.numFaces());
  std::map<std::array<int, 3>, int> faceSet;
  for (int f = 0; f < mesh.numFaces(); ++f) {
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      if (v < 0 || v >= n)
        throw InvalidArgument("mesh: " + faceName(f, mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)) +
                              " refers to vertex " + std::to_string(v) + ", but the mesh has " + std::to_string(n) +
                              " vertices");
      t[k] = rep[v];
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || faceArea(mesh, t[0], t[1], t[2]) <= areaTol) {
      ++report.removedDegenerateFaces;
      continue;
    }
    std::array<int, 3> key = t;
    std::sort(key.begin(), key.end());
    if (!faceSet.emplace(key, f).second) {
      ++report.removedDuplicateFaces;
      continue;
    }
    faces.push_back(t);
  }

  // Vertex renumbering: merged copies always go; unreferenced ones on request.
  std::vector<char> keep(n, 0);
  for (int i = 0; i < n; ++i) keep[i] = rep[i] == i;
  if (options.removeUnreferencedVertices) {
    std::vector<char> used(n, 0);
    for (const auto& t : faces) for (int v : t) used[v] = 1;
    for (int i = 0; i < n; ++i)
      if (keep[i] && !used[i]) { keep[i] = 0; ++report.removedUnreferencedVertices; }
  }
  std::vector<int> newIndex(n, -1);
  int count = 0;
  for (int i = 0; i < n; ++i)
    if (keep[i]) newIndex[i] = count++;

  TriangleMesh out;
  out.V.resize(count, 3);
  for (int i = 0; i < n; ++i)
    if (keep[i]) out.V.row(newIndex[i]) = mesh.V.row(i);
  out.F.resize(static_cast<int>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) out.F(static_cast<int>(f), k) = newIndex[faces[f][k]];
  for (const auto& [name, values] : mesh.pointData) {
    if (values.rows() != n) continue;
    Eigen::MatrixXd v(count, values.cols());
    for (int i = 0; i < n; ++i)
      if (keep[i]) v.row(newIndex[i]) = values.row(i);
    out.pointData[name] = v;
  }
  // Remaining non-manifold edges are an error naming the edge (thrown by the topology).
  MeshTopology check(out);
  (void)check;
  if (reportOut) *reportOut = report;
  return out;
}

}  // namespace pssm
