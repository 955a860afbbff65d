#pragma once
// Adjacency of a triangle mesh, built once in O(V + F): unique undirected edges, the faces on
// each edge, the edge opposite each face corner, vertex one-rings and incident faces (CSR), plus
// edge lengths and corner angles. Construction throws InvalidArgument naming the element when
// an index is out of range, a face repeats a vertex, or an edge is shared by more than two faces
// (use repairMesh() first for such input).
#include <array>
#include <vector>

#include "pssm/Common/TriangleMesh.h"

namespace pssm {

class MeshTopology {
public:
  explicit MeshTopology(const TriangleMesh& mesh);

  int numVertices() const { return numVertices_; }
  int numFaces() const { return static_cast<int>(faces_.size()); }
  int numEdges() const { return static_cast<int>(edgeVerts_.size()); }

  const std::array<int, 3>& face(int f) const { return faces_[f]; }
  /// Edge endpoints, first < second.
  const std::array<int, 2>& edgeVertices(int e) const { return edgeVerts_[e]; }
  /// The two faces on edge e; the second is -1 on a boundary edge.
  const std::array<int, 2>& edgeFaces(int e) const { return edgeFaces_[e]; }
  /// The edge opposite corner k (0..2) of face f.
  int faceEdge(int f, int k) const { return faceEdges_[f][k]; }
  /// The face across the edge opposite corner k of face f, or -1 on a boundary.
  int oppositeFace(int f, int k) const;
  bool isBoundaryEdge(int e) const { return edgeFaces_[e][1] < 0; }
  /// Index of vertex v within face f (0..2), or -1.
  int cornerOf(int f, int v) const;

  /// One-ring neighbours of v (sorted ascending).
  const int* neighboursBegin(int v) const { return ringIndex_.data() + ringStart_[v]; }
  const int* neighboursEnd(int v) const { return ringIndex_.data() + ringStart_[v + 1]; }
  int valence(int v) const { return ringStart_[v + 1] - ringStart_[v]; }
  /// Faces incident to v.
  const int* facesBegin(int v) const { return vfIndex_.data() + vfStart_[v]; }
  const int* facesEnd(int v) const { return vfIndex_.data() + vfStart_[v + 1]; }

  double edgeLength(int e) const { return edgeLength_[e]; }
  const std::vector<double>& edgeLengths() const { return edgeLength_; }
  double meanEdgeLength() const { return meanEdgeLength_; }
  /// Interior angle (radians) at corner k of face f, from the edge lengths.
  double cornerAngle(int f, int k) const;
  /// Length of the side of face f opposite corner k.
  double sideLength(int f, int k) const { return edgeLength_[faceEdges_[f][k]]; }

private:
  int numVertices_ = 0;
  std::vector<std::array<int, 3>> faces_;
  std::vector<std::array<int, 3>> faceEdges_;
  std::vector<std::array<int, 2>> edgeVerts_, edgeFaces_;
  std::vector<int> ringStart_, ringIndex_, vfStart_, vfIndex_;
  std::vector<double> edgeLength_;
  double meanEdgeLength_ = 0;
};

}  // namespace pssm
