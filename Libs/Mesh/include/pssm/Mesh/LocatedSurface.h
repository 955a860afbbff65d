#pragma once
// A surface mesh attached to a domain, with points located on its triangles: the piece shared by
// the geodesic interactions (GeodesicSurfaceDomain) and the per-vertex correspondence features
// (geodesic distances to landmarks, .fea / point-data attributes; SurfaceFields). Holds the mesh,
// a closest-point tree over its faces, each face's in-plane frame and the faces' connected
// components. Read-only after construction, so thread-safe; every query is a function of its
// arguments only (deterministic). See docs/algorithms/landmark-features.md.
#include <vector>

#include <Eigen/Core>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Mesh/ClosestPointTree.h"
#include "pssm/Mesh/SurfacePoint.h"

namespace pssm {

/// A face in its own plane: corner 0 at the origin, corner 1 on +x (axes u, v in 3D).
struct FaceFrame {
  Eigen::Vector3d origin, u, v;
  Eigen::Vector2d q1, q2;
  Eigen::Matrix2d sourceInverse;  ///< inverse of the rows 2 q_k^T (virtual source)
  Eigen::Matrix2d baryInverse;    ///< inverse of the columns (q1, q2) (barycentrics)
  bool wellConditioned = false;

  Eigen::Vector2d coords(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d r = p - origin;
    return {r.dot(u), r.dot(v)};
  }
  Eigen::Vector3d lift(const Eigen::Vector2d& w) const { return w.x() * u + w.y() * v; }
  Eigen::Vector3d normal() const { return u.cross(v); }
  /// Barycentrics of an in-plane point (corner weights 0, 1, 2), unclamped.
  Eigen::Vector3d bary(const Eigen::Vector2d& y) const {
    const Eigen::Vector2d l = baryInverse * y;
    return {1.0 - l.x() - l.y(), l.x(), l.y()};
  }
  /// The virtual source: the in-plane point at distance d_k from corner k (least-squares in the
  /// differences of the circle equations; exact when the distances are those of a point source).
  Eigen::Vector2d source(const double d[3]) const {
    Eigen::Vector2d rhs(d[0] * d[0] - d[1] * d[1] + q1.squaredNorm(), d[0] * d[0] - d[2] * d[2] + q2.squaredNorm());
    return sourceInverse * rhs;
  }
  /// The in-plane gradients (3D, in the face plane) of the three barycentric coordinates.
  void baryGradients(Eigen::Vector3d g[3]) const;
};

/// The frame of face f of `mesh`.
FaceFrame faceFrameOf(const TriangleMesh& mesh, int f);

class LocatedSurface {
public:
  /// Throws InvalidArgument when the mesh has no faces, a face refers to a missing vertex or a
  /// coordinate is not finite.
  explicit LocatedSurface(TriangleMesh mesh);

  const TriangleMesh& mesh() const { return mesh_; }
  int numFaces() const { return mesh_.numFaces(); }
  int numVertices() const { return mesh_.numVertices(); }
  const FaceFrame& frame(int f) const { return frames_[std::size_t(f)]; }
  double meanEdge() const { return meanEdge_; }

  /// The face closest to x (ties: lowest face); -1 when x is not finite.
  int locate(const Eigen::Vector3d& x) const;
  /// The hint when x projects inside the hint's face (barycentrics >= -1e-9) within half a mean
  /// edge of its plane; else locate(x).
  int locate(const Eigen::Vector3d& x, int hint) const;
  /// Exactly locate(x), searched from a guess (the face of a point near x, e.g. the particle's
  /// previous face): the closest-face search starts bounded by x's distance to the guess, so it
  /// visits few tree nodes when the guess is good; any guess (or -1) gives the same answer.
  int locateNear(const Eigen::Vector3d& x, int guess) const;
  /// The closest surface point (face + barycentrics) and its Euclidean distance from x (face -1
  /// when x is not finite).
  SurfacePoint closestPoint(const Eigen::Vector3d& x, double* distance = nullptr) const;
  /// Barycentrics of x's projection onto face f's plane, clamped into the triangle (the closest
  /// point of the triangle when the projection falls outside).
  Eigen::Vector3d barycentrics(int f, const Eigen::Vector3d& x) const;

  /// Connected components over shared vertices: 0 is the one with the most faces (ties: the one
  /// holding the lowest face), then by decreasing size.
  int numComponents() const { return numComponents_; }
  int componentOfFace(int f) const { return faceComponent_[std::size_t(f)]; }
  int componentOfVertex(int v) const { return vertexComponent_[std::size_t(v)]; }
  int componentFaces(int c) const { return componentFaces_[std::size_t(c)]; }

private:
  TriangleMesh mesh_;
  ClosestPointTree tree_;
  std::vector<FaceFrame> frames_;
  double meanEdge_ = 0;
  int numComponents_ = 0;
  std::vector<int> faceComponent_, vertexComponent_, componentFaces_;
};

}  // namespace pssm
