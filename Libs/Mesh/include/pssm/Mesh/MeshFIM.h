#pragma once
// MeshFIM: the fast iterative method for the eikonal equation on triangle meshes (Fu, Jeong,
// Pan, Kirby, Whitaker, SIAM J. Sci. Comput. 33(5), 2011), CPU version.
//
// Precompute/solve split: the constructor builds, once per mesh, every vertex's update
// triangles in an intrinsic unfolded frame (obtuse corners are split into virtual triangles by
// unfolding neighbouring faces, Kimmel & Sethian 1998), the dependents of each vertex and the
// per-face slowness. solve() then runs the active-list iteration for one source set; solveBatch()
// runs many source sets in parallel (OpenMP over sources, results identical for any thread count).
//
// Two local updates: the planar Hopf-Lax update (first order; exact for a plane wave) and the
// virtual-source update (the wavefront is a circle around a virtual source unfolded into the
// triangle's plane; exact for a point source on developable patches). The virtual-source update
// is used only when both upwind vertices got their value from the same point source.
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Mesh/MeshTopology.h"
#include "pssm/Mesh/SurfacePoint.h"

namespace pssm {

enum class LocalUpdate {
  Planar,         ///< plane-wave (Hopf-Lax) update on every triangle
  VirtualSource,  ///< circular wavefront around a virtual source where both upwind values share a point source
};

struct FimOptions {
  LocalUpdate update = LocalUpdate::VirtualSource;
  /// Stop distance d_max: vertices farther than this do not activate their neighbours (the
  /// front overshoots by about one ring). Infinity = whole mesh.
  double stopDistance = std::numeric_limits<double>::infinity();
  /// Convergence tolerance per vertex, relative to the mean edge length.
  double tolerance = 1e-6;
  /// Safety bound on the number of sweeps over the active list.
  int maxSweeps = 1000000;
};

/// Where distance is zero.
struct GeodesicSources {
  std::vector<int> vertices;          ///< source vertices
  std::vector<SurfacePoint> points;   ///< source points anywhere on the surface
  /// Known distances at vertices (vertex, value >= 0), e.g. a narrow band around a curve.
  std::vector<std::pair<int, double>> vertexValues;
  /// true: each vertex and point is its own point source (the virtual-source update applies to
  /// values from one source); false: together they form one region, e.g. a curve (planar only).
  bool pointSources = true;

  static GeodesicSources vertex(int v) { GeodesicSources s; s.vertices = {v}; return s; }
  static GeodesicSources point(const SurfacePoint& p) { GeodesicSources s; s.points = {p}; return s; }
  static GeodesicSources region(std::vector<int> vs) {
    GeodesicSources s; s.vertices = std::move(vs); s.pointSources = false; return s;
  }
};

struct FimStatistics {
  int sweeps = 0;
  long long vertexSolves = 0;     ///< calls of the per-vertex update (each scans its triangles)
  int touchedVertices = 0;
  bool converged = true;          ///< false when maxSweeps stopped the iteration
};

/// Setup summary of a solver.
struct FimSetupInfo {
  int obtuseCorners = 0;          ///< corners > 90 degrees in the mesh
  int splitCorners = 0;           ///< of those, split into acute virtual triangles
  int unsplitCorners = 0;         ///< no acute split found (boundary or too far): kept as is
  double updateTrianglesPerVertex = 0;
};

class MeshFIM {
public:
  /// Build the solver. `speed` (optional, n entries > 0) is the per-vertex speed f; a face's
  /// slowness is the mean of 1/f over its corners. Throws InvalidArgument on bad meshes or speeds.
  explicit MeshFIM(const TriangleMesh& mesh, const Eigen::VectorXd* speed = nullptr);

  int numVertices() const { return numVertices_; }
  double meanEdgeLength() const { return meanEdge_; }
  const FimSetupInfo& setupInfo() const { return setup_; }

  /// Reusable per-thread state; its size follows the mesh, resets touch only visited vertices.
  class Workspace {
  public:
    Workspace() = default;

  private:
    friend class MeshFIM;
    std::vector<double> T;
    std::vector<int> label;
    std::vector<uint8_t> state;
    std::vector<int> touched, active, next;
  };

  /// Distance of every vertex (+infinity where not reached). Throws InvalidArgument on bad sources.
  std::vector<double> solve(const GeodesicSources& sources, const FimOptions& options = {},
                            FimStatistics* stats = nullptr) const;
  /// One field per source set, in parallel over the sets (deterministic). `stats` (optional)
  /// receives one entry per set: whether its iteration converged, sweeps, solves.
  std::vector<std::vector<double>> solveBatch(const std::vector<GeodesicSources>& sources,
                                              const FimOptions& options = {},
                                              std::vector<FimStatistics>* stats = nullptr) const;
  /// Sparse form: calls visit(vertex, distance) for every reached vertex with distance <=
  /// options.stopDistance, in the order the vertices were first reached; `ws` is reset afterwards.
  template <class Visit>
  void solveSparse(const GeodesicSources& sources, const FimOptions& options, Workspace& ws, Visit&& visit,
                   FimStatistics* stats = nullptr) const {
    run(sources, options, ws, stats);
    for (int v : ws.touched)
      if (ws.T[v] <= options.stopDistance) visit(v, ws.T[v]);
    reset(ws);
  }

private:
  /// Update triangle of vertex C from upwind vertices A, B in the unfolded frame A = (0, 0),
  /// B = (c, 0), C = (s0, -h), h >= 0; lengths are already multiplied by the slowness.
  struct UpdateTriangle {
    int A, B;
    double c, s0, h, b, a;  ///< b = |AC|, a = |BC|
  };
  void buildUpdateTriangles(const MeshTopology& topo, const std::vector<double>& faceSlowness);
  void run(const GeodesicSources& sources, const FimOptions& options, Workspace& ws, FimStatistics* stats) const;
  void reset(Workspace& ws) const;
  inline double update(int v, const Workspace& ws, bool circular, int& labelOut) const;

  int numVertices_ = 0;
  double meanEdge_ = 0;
  std::vector<int> triStart_;
  std::vector<UpdateTriangle> tris_;
  std::vector<int> depStart_, depIndex_;  ///< vertices whose update triangles read v
  std::vector<std::array<int, 3>> faces_;
  std::vector<std::array<double, 3>> faceSides_;  ///< side opposite each corner, times slowness
  FimSetupInfo setup_;
};

/// Dijkstra on the edge graph (a baseline: its error does not vanish under refinement).
std::vector<double> edgeGraphDistance(const MeshTopology& topology, const std::vector<int>& sources);

}  // namespace pssm
