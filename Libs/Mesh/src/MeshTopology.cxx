#include "pssm/Mesh/MeshTopology.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
std::string faceText(int f, const std::array<int, 3>& t) {
  return "face " + std::to_string(f) + " (" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
         std::to_string(t[2]) + ")";
}

// CSR from (key, value) pairs given as a count pass and a fill pass over `n` keys.
template <class ForEach>
void buildCsr(int nKeys, ForEach forEach, std::vector<int>& start, std::vector<int>& index) {
  start.assign(nKeys + 1, 0);
  forEach([&](int key, int) { ++start[key + 1]; });
  for (int i = 0; i < nKeys; ++i) start[i + 1] += start[i];
  index.resize(start[nKeys]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  forEach([&](int key, int value) { index[fill[key]++] = value; });
}
}  // namespace

MeshTopology::MeshTopology(const TriangleMesh& mesh) : numVertices_(mesh.numVertices()) {
  const int nf = mesh.numFaces();
  faces_.resize(nf);
  for (int f = 0; f < nf; ++f) {
    std::array<int, 3> t{mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= numVertices_)
        throw InvalidArgument("mesh: " + faceText(f, t) + " refers to vertex " + std::to_string(t[k]) +
                              ", but the mesh has " + std::to_string(numVertices_) + " vertices");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidArgument("mesh: " + faceText(f, t) + " repeats a vertex (degenerate face; repair the mesh)");
    faces_[f] = t;
  }

  // Half-edges bucketed by their smaller vertex (counting sort), matched by the larger one.
  std::vector<int> heStart, heIndex;  // half-edge id = 3 f + k (edge opposite corner k)
  auto forEachHalfEdge = [&](auto&& emit) {
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        int a = faces_[f][(k + 1) % 3], b = faces_[f][(k + 2) % 3];
        emit(std::min(a, b), 3 * f + k);
      }
  };
  buildCsr(numVertices_, forEachHalfEdge, heStart, heIndex);
  faceEdges_.assign(nf, {-1, -1, -1});
  edgeVerts_.reserve(nf * 3 / 2 + 16);
  edgeFaces_.reserve(nf * 3 / 2 + 16);
  for (int v = 0; v < numVertices_; ++v) {
    const int first = static_cast<int>(edgeVerts_.size());
    for (int i = heStart[v]; i < heStart[v + 1]; ++i) {
      const int he = heIndex[i], f = he / 3, k = he % 3;
      const int a = faces_[f][(k + 1) % 3], b = faces_[f][(k + 2) % 3];
      const int w = std::max(a, b);
      int e = -1;
      for (int c = first; c < static_cast<int>(edgeVerts_.size()); ++c)
        if (edgeVerts_[c][1] == w) { e = c; break; }
      if (e < 0) {
        e = static_cast<int>(edgeVerts_.size());
        edgeVerts_.push_back({v, w});
        edgeFaces_.push_back({f, -1});
      } else if (edgeFaces_[e][1] < 0) {
        edgeFaces_[e][1] = f;
      } else {
        throw InvalidArgument("mesh: non-manifold edge (" + std::to_string(v) + ", " + std::to_string(w) +
                              ") is shared by faces " + std::to_string(edgeFaces_[e][0]) + ", " +
                              std::to_string(edgeFaces_[e][1]) + " and " + std::to_string(f) +
                              " (more than two; repair or split the mesh)");
      }
      faceEdges_[f][k] = e;
    }
  }

  // Vertex one-rings from the edges, incident faces from the faces.
  buildCsr(numVertices_, [&](auto&& emit) {
    for (const auto& ev : edgeVerts_) { emit(ev[0], ev[1]); emit(ev[1], ev[0]); }
  }, ringStart_, ringIndex_);
  for (int v = 0; v < numVertices_; ++v) std::sort(ringIndex_.begin() + ringStart_[v], ringIndex_.begin() + ringStart_[v + 1]);
  buildCsr(numVertices_, [&](auto&& emit) {
    for (int f = 0; f < nf; ++f) for (int k = 0; k < 3; ++k) emit(faces_[f][k], f);
  }, vfStart_, vfIndex_);

  edgeLength_.resize(edgeVerts_.size());
  double sum = 0;
  for (size_t e = 0; e < edgeVerts_.size(); ++e) {
    edgeLength_[e] = (mesh.V.row(edgeVerts_[e][0]) - mesh.V.row(edgeVerts_[e][1])).norm();
    sum += edgeLength_[e];
  }
  meanEdgeLength_ = edgeVerts_.empty() ? 0.0 : sum / static_cast<double>(edgeVerts_.size());
}

int MeshTopology::oppositeFace(int f, int k) const {
  const auto& ef = edgeFaces_[faceEdges_[f][k]];
  return ef[0] == f ? ef[1] : ef[0];
}

int MeshTopology::cornerOf(int f, int v) const {
  for (int k = 0; k < 3; ++k)
    if (faces_[f][k] == v) return k;
  return -1;
}

double MeshTopology::cornerAngle(int f, int k) const {
  const double a = sideLength(f, k), b = sideLength(f, (k + 1) % 3), c = sideLength(f, (k + 2) % 3);
  if (b <= 0 || c <= 0) return 0.0;
  const double cosA = std::clamp((b * b + c * c - a * a) / (2 * b * c), -1.0, 1.0);
  return std::acos(cosA);
}

}  // namespace pssm
