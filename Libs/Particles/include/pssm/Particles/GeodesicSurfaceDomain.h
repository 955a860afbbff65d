#pragma once
// Geodesic particle interactions (dissertation Chapter 5; issue 12, item 2): a decorator that
// gives any 3D domain (an image's zero level set, a mesh) the geodesic distance of a triangle
// mesh of its surface, for the sampling entropy. See docs/algorithms/geodesic-interactions.md.
//  - Everything geometric (projection, moves, normals, curvature, bounds, constraints, virtual
//    particles) is the wrapped domain's: particles live where they lived.
//  - Distances: a GeodesicTable (MeshFIM with the virtual-source update, one run per vertex,
//    stop distance d_max) expanded into per-vertex rows sorted by column for O(log K) look-up.
//    A point is located on the mesh by its closest point (face + barycentrics); the distance of
//    two points comes from the 9 vertex pairs of their faces, by trilateration (a virtual
//    source in each face's plane; default) or the chapter's two-layer barycentric interpolation.
//    On a convex patch the interpolated distance can undercut the chord by its error (about 1%
//    at 3 edges, less beyond); it is used as it is (a max with the chord would turn the offset
//    off the surface), so a pair just beyond the Euclidean neighbourhood radius is cut there as
//    a Euclidean pair would be (its kernel weight there is exp(-4.5)).
//  - The offset grad_x(d^2 / 2) points along the geodesic at x (from the virtual source), not
//    along the chord: o = x - S for trilateration (exactly grad(d^2/2) of the interpolated d), and
//    for the two-layer scheme d times the unit direction of its interpolant's gradient (that
//    gradient is not a unit vector; the offset's length must be the distance).
//  - Range: all 9 vertex pairs of two points within intrinsicRange() = 0.9 d_max - 2 e_95 of
//    each other are in the table when both faces' edges are at most e_95, the 95th percentile of
//    the edge lengths (a decimated mesh has a few long edges on flat parts; the maximum would
//    inflate the table several times); a pair beyond the table is "far" (infinite offset: no
//    interaction). The optimizer cuts a particle's geodesic neighbourhood
//    at that range; a particle with no neighbour within it (early split rounds, few particles)
//    uses Euclidean distances for that update (see SurfaceDomain).
// No Mesh or VTK type in this header.
#include <memory>
#include <string>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Particles/SurfaceDomain.h"

namespace pssm {

class LocatedSurface;  // pssm/Mesh/LocatedSurface.h

enum class GeodesicInterpolation {
  Trilateration,        ///< virtual source in each face's plane (exact on developable patches)
  TwoLayerBarycentric,  ///< D(x, y) = sum_i a_i sum_j b_j d(v_i, w_j) (the chapter's scheme)
};

struct GeodesicDomainOptions {
  double maxDistance = 0;  ///< the table's d_max (physical units); must be > 0
  GeodesicInterpolation interpolation = GeodesicInterpolation::Trilateration;
  /// Where the table's distance g of a pair is within this relative tolerance of the chord c
  /// (g <= (1 + t) c, or shorter than the chord), the pair uses the chord; from (1 + 2t) c on the
  /// table's geodesic; in between a smooth blend. On a smooth patch the geodesic exceeds the chord
  /// by about c^2 / (24 R^2) (R the radius of curvature), far below the table's interpolation
  /// error (about 1-2% at a few edges, more on irregular decimated meshes), so there the chord is
  /// the better estimate of the geodesic; across a gap or around a tight fold the table's detour
  /// is large and is used. 0: the table everywhere. The default 1 leaves the table the detours of
  /// 2x and more (gaps, folds): measured on the coffee beans, handing it shorter detours (creases,
  /// where a decimated surface's distances err most) raised the leakage of the model every time
  /// (docs/algorithms/geodesic-interactions.md).
  double chordTolerance = 1.0;
};

/// What was built, for the run summary and the benchmarks.
struct GeodesicDomainInfo {
  int vertices = 0, faces = 0;
  double maxDistance = 0;       ///< d_max
  double range = 0;             ///< intrinsicRange()
  double meanEdge = 0, maxEdge = 0;
  double edge95 = 0;            ///< 95th percentile of the edge lengths (edgeQuantile)
  long long storedPairs = 0;    ///< vertex pairs within d_max
  long long tableBytes = 0;     ///< the packed GeodesicTable (freed after expansion)
  long long lookupBytes = 0;    ///< the expanded rows kept for the run
  int unconvergedRows = 0;
  double buildSeconds = 0;      ///< FIM runs and expansion (wall)
};

class GeodesicSurfaceDomain final : public SurfaceDomain<3> {
public:
  /// `surface`: a mesh of the inner domain's surface in its local coordinates (for a mesh domain,
  /// its own mesh or a decimated copy). Throws InvalidArgument naming `subject` when the mesh is
  /// empty or not usable by MeshFIM, or maxDistance is not positive. The constraints are the
  /// inner domain's.
  GeodesicSurfaceDomain(std::shared_ptr<const SurfaceDomain<3>> inner, const TriangleMesh& surface,
                        const GeodesicDomainOptions& options, const std::string& subject);
  ~GeodesicSurfaceDomain() override;

  bool tryProject(const Point& x, Point& out) const override { return inner_->tryProject(x, out); }
  Point normal(const Point& x) const override { return inner_->normal(x); }
  Mat normalJacobian(const Point& x) const override { return inner_->normalJacobian(x); }
  Curvatures principalCurvatures(const Point& x) const override { return inner_->principalCurvatures(x); }
  bool isInside(const Point& x) const override { return inner_->isInside(x); }
  double clampStep(const Point& x, const Point& step) const override { return inner_->clampStep(x, step); }
  Point firstParticle() const override { return inner_->firstParticle(); }
  std::vector<Point> surfaceSamples(std::size_t maxCount) const override { return inner_->surfaceSamples(maxCount); }
  Point lowerBound() const override { return inner_->lowerBound(); }
  Point upperBound() const override { return inner_->upperBound(); }
  double spacing() const override { return inner_->spacing(); }
  StepResult<3> move(const Point& x, const Point& step) const override { return inner_->move(x, step); }
  void virtualParticles(const Point& x, double maxDistance, std::vector<Point>& out) const override {
    inner_->virtualParticles(x, maxDistance, out);
  }
  bool hasVirtualParticles() const override { return inner_->hasVirtualParticles(); }

  bool euclidean() const override { return false; }
  bool locatesPoints() const override { return true; }
  /// The face of the surface mesh closest to x (ties: lowest face); -1 when x is not finite.
  int locateKey(const Point& x) const override;
  /// The hint when x projects inside the hint's face (barycentrics >= -1e-9) within half a mean
  /// edge of its plane; else locateKey(x).
  int locateKey(const Point& x, int hint) const override;
  /// Trilateration: the virtual source of b in keyA's plane (inside one face: b itself).
  bool distanceSource(const Point& a, int keyA, const Point& b, int keyB, Point& source,
                      Point& planeNormal) const override;
  /// Geodesic distance (+infinity beyond the table).
  double distance(const Point& a, const Point& b) const override;
  Point distanceOffset(const Point& a, const Point& b) const override;
  Point distanceOffset(const Point& a, int keyA, const Point& b, int keyB) const override;
  /// The chord a - b where |tableOffset| <= (1 + t) |a - b|, tableOffset from (1 + 2t) |a - b| on,
  /// (1 - w) (a - b) + w tableOffset between (w the smoothstep of the excess), t = chordTolerance;
  /// an infinite tableOffset (beyond the table) is kept.
  Point chordBlend(const Point& a, const Point& b, const Point& tableOffset) const override;
  /// Keeps the candidates with distance() < radius (locating every point: slow; the optimizer
  /// refines with keys instead).
  void refineNeighbors(const Point& x, double radius, const PositionsD<3>& positions,
                       std::vector<Neighbor>& found) const override;
  double intrinsicRange() const override;

  /// The q-quantile (0..1) of the edge lengths of `mesh` (each face's three edges; 0 when empty).
  static double edgeQuantile(const TriangleMesh& mesh, double q);

  const SurfaceDomain<3>& inner() const { return *inner_; }
  const TriangleMesh& surface() const;
  /// The located surface mesh (shared: the landmark and attribute features reuse it).
  std::shared_ptr<const LocatedSurface> locatedSurface() const;
  const GeodesicDomainInfo& info() const;
  const GeodesicDomainOptions& options() const;

  /// The interactions of a particle configuration across gaps. Particle i interacts with every j
  /// within radii[i] (its neighbourhood, neighbourhood_to_sigma * sigma_i) by Euclidean distance;
  /// such a pair is across a gap when its geodesic distance is beyond radii[i] and more than
  /// 1.5 times the Euclidean one (a detour: on a smooth patch the two agree to O(d^3)).
  struct GapCount {
    long long interactions = 0;  ///< directed pairs (i, j) within radii[i] by Euclidean distance
    long long acrossGap = 0;     ///< of those, across a gap
    long long acrossGapUsed = 0; ///< of those, the ones the sampling term uses (see gapInteractions)
  };
  /// Gaps are classified by the table's distance (not the chord blend); a gap pair counts as used
  /// in a geodesic update when its blended distance (chordBlend: the chord for a detour below
  /// 1 + 2 chordTolerance) is within the radius.
  /// `geodesicRun`: the optimizer used this domain's distances for particle i, its neighbourhood
  /// cut at intrinsicRange(), unless no particle was within the range (then a Euclidean update,
  /// which uses its gap pairs); otherwise every gap pair is used. Pairs beyond the table count
  /// as across a gap.
  GapCount gapInteractions(const PositionsD<3>& positions, const std::vector<double>& radii, bool geodesicRun) const;

private:
  struct Impl;
  std::shared_ptr<const SurfaceDomain<3>> inner_;
  std::unique_ptr<const Impl> impl_;
};

}  // namespace pssm
