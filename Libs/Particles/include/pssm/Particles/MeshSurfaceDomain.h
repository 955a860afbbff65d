#pragma once
// A triangle mesh as a particle domain (the reference's `domain_type mesh`; issue 12, item 1).
// See docs/algorithms/mesh-domain.md.
//  - Input: any file MeshIO reads, or a TriangleMesh. It is cleaned once: duplicate vertices
//    merged, zero-area and duplicate faces dropped (a warning), unreferenced vertices dropped,
//    several connected components reduced to the largest by area (a warning), face orientation
//    made consistent and, on a closed mesh, outward. Non-finite coordinates, non-manifold edges
//    (three or more faces on one edge), non-orientable meshes and meshes with no face left are
//    refused: InvalidArgument naming the file.
//  - Projection: the closest point of the mesh (ClosestPointTree, an AABB hierarchy).
//  - Steps (move): the tangent step is walked along the surface, straight inside a face and
//    unfolded across each edge it crosses (the angle to the edge is kept), so its length on the
//    surface is the step's length in the face plane. A walk stops at a boundary edge, just inside
//    it, so particles never leave an open mesh.
//  - Normals: angle-weighted vertex normals interpolated with the barycentric coordinates and
//    normalized (continuous across faces); normalJacobian is its exact derivative inside a face.
//  - Curvature: per face the symmetric tangential part of that normal field's derivative (a
//    shape operator), averaged area-weighted onto the vertices, smoothed over one-rings and
//    interpolated; principal curvatures are its eigenvalues in the tangent plane at x.
//  - Open meshes: boundary edges repel particles like the virtual particles of cutting planes
//    (virtualParticles adds the closest boundary point), and the walk clamps at them.
//  - 3D only: 2D contours (polylines) are not mesh domains (the registry refuses them).
// No VTK and no Mesh component in this header: the mesh work is in the .cxx.
#include <memory>
#include <string>
#include <vector>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Particles/SurfaceDomain.h"

namespace pssm {

struct MeshDomainOptions {
  /// Several connected components: keep the one of largest area and warn (true) or refuse (false).
  bool keepLargestComponent = true;
  /// One-ring averaging passes over the vertex curvature tensors (0: the area-weighted face
  /// average only). Curvature drives the adaptivity term; a per-face shape operator of a real
  /// (segmentation-derived) mesh is noisy, as the Hessian of a binary DT is.
  int curvatureSmoothingRings = 2;
  /// Where a walk stops at a boundary edge: this fraction of the mean edge length inside it.
  double boundaryInset = 1e-3;
};

/// What the cleaning at construction changed.
struct MeshDomainRepair {
  int mergedVertices = 0;
  int removedDegenerateFaces = 0;  ///< repeated vertex or zero area
  int removedDuplicateFaces = 0;
  int removedUnreferencedVertices = 0;
  int components = 1;              ///< connected components of the input (after the repairs above)
  int removedComponentFaces = 0;   ///< faces of the components that were dropped
  int flippedFaces = 0;            ///< faces re-oriented (consistency, or all of a closed inward mesh)
  bool changed() const {
    return mergedVertices + removedDegenerateFaces + removedDuplicateFaces + removedUnreferencedVertices +
               removedComponentFaces + flippedFaces > 0;
  }
};

class MeshSurfaceDomain final : public SurfaceDomain<3> {
public:
  /// A point of the mesh: face, barycentric weights of F(face, 0..2), position.
  struct Location {
    int face = -1;
    Eigen::Vector3d bary = Eigen::Vector3d::Zero();
    Point position = Point::Zero();
    double distance = 0;  ///< from the query point
  };
  /// The result of walking a step along the surface.
  struct Walk {
    Location end;
    double length = 0;         ///< distance walked on the surface
    double requested = 0;      ///< length of the step's projection onto the start face
    int crossings = 0;         ///< edges crossed
    bool hitBoundary = false;  ///< stopped at a boundary edge
    bool stalled = false;      ///< stopped by the crossing bound (a walk spinning round a vertex)
  };

  /// From a mesh file (any format MeshIO reads). Throws IOError (missing, unreadable) or
  /// InvalidArgument naming the file (see the cleaning rules above).
  explicit MeshSurfaceDomain(const std::string& path, MeshDomainOptions options = {});
  /// From an in-memory mesh; `subject` names it in messages.
  MeshSurfaceDomain(const TriangleMesh& mesh, MeshDomainOptions options, const std::string& subject);
  ~MeshSurfaceDomain() override;

  bool tryProject(const Point& x, Point& out) const override;
  Point normal(const Point& x) const override;
  Mat normalJacobian(const Point& x) const override;
  Curvatures principalCurvatures(const Point& x) const override;
  /// Finite and within the mesh's bounding box grown by 10% of its diagonal (points are
  /// projected onto the mesh anyway; this bounds what the neighbour grid sees).
  bool isInside(const Point& x) const override;
  double clampStep(const Point& x, const Point& step) const override;
  /// The centroid of the face farthest along (1,1,1) (ties: lowest face index) that satisfies the
  /// constraints, preferring faces with no boundary edge.
  Point firstParticle() const override;
  /// The vertices off the boundary that satisfy the constraints (all valid vertices when none
  /// is off it), an even subsample when more than maxCount.
  std::vector<Point> surfaceSamples(std::size_t maxCount) const override;
  Point lowerBound() const override;
  Point upperBound() const override;
  /// Mean edge length.
  double spacing() const override;
  /// Walks the step (see walk()) instead of projecting x + step; the constraint limiter cuts the
  /// step first and the end point must satisfy the constraints (else halved, at most 4 tries).
  StepResult<3> move(const Point& x, const Point& step) const override;
  /// The constraints' virtual particles plus, on an open mesh, the closest boundary point when it
  /// is nearer than maxDistance.
  void virtualParticles(const Point& x, double maxDistance, std::vector<Point>& out) const override;
  bool hasVirtualParticles() const override;

  /// Closest point of the mesh to x (ties: lowest face).
  Location locate(const Point& x) const;
  /// Walk from locate(x) along `step` projected onto that face's plane.
  Walk walk(const Point& x, const Point& step) const;
  /// Euclidean distance from x to the nearest boundary edge (+infinity on a closed mesh).
  double distanceToBoundary(const Point& x) const;

  /// The cleaned mesh the domain lives on.
  const TriangleMesh& mesh() const;
  const MeshDomainRepair& repair() const;
  int boundaryEdgeCount() const;
  const MeshDomainOptions& options() const;

private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

}  // namespace pssm
