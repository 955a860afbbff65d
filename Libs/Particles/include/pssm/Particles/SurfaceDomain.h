#pragma once
// The surface particles of one shape (one anatomy) live on: the optimizer's domain interface.
// Abstract so that mesh and contour domains are added beside ImplicitSurfaceDomain without
// changing the particle system or the optimizer: projection, moves across the surface, normals,
// curvature, the distance between two surface points and the neighbour query are all here
// (docs/architecture.md, "Adding a domain"). All methods are const and thread-safe: a domain is
// read-only after construction.
//
// Positions are in the domain's own (local, image physical) coordinates.
#include <limits>
#include <memory>
#include <vector>

#include "pssm/Particles/Constraints.h"
#include "pssm/Particles/Geometry.h"
#include "pssm/Particles/Neighborhood.h"

namespace pssm {

enum class StepStatus {
  Accepted,   ///< the full step was taken (then projected)
  Shortened,  ///< a shorter step was taken: a constraint, the image bounds or the band cut it
  Rejected    ///< no step possible (projection failed or ended invalid): position unchanged
};

template <unsigned D>
struct StepResult {
  PointD<D> position;   ///< new position (on the surface, inside, constraints satisfied)
  StepStatus status = StepStatus::Accepted;
  double fraction = 1;  ///< fraction of the requested step actually used before projection
};

template <unsigned D>
class SurfaceDomain {
public:
  using Point = PointD<D>;
  using Mat = MatrixD<D>;
  using Curvatures = Eigen::Matrix<double, int(D) - 1, 1>;

  virtual ~SurfaceDomain() = default;

  /// Closest surface point reached from x (Newton for implicit surfaces). Returns false (and
  /// leaves `out` unspecified) when it does not converge or leaves the domain.
  virtual bool tryProject(const Point& x, Point& out) const = 0;
  /// As tryProject; throws NumericalError naming the point on failure.
  Point project(const Point& x) const;

  /// Unit outward normal at (or near) x.
  virtual Point normal(const Point& x) const = 0;
  /// v minus its component along normal(x).
  Point projectToTangent(const Point& x, const Point& v) const {
    const Point n = normal(x);
    return v - n.dot(v) * n;
  }
  /// Derivative of the unit normal field, dn/dx (D x D): (I - n n^T) H / |grad phi|. Used for the
  /// Jacobian of surface-normal correspondence features.
  virtual Mat normalJacobian(const Point& x) const = 0;
  /// Principal curvatures (D-1 values, descending); a sphere of radius r gives 1/r (convex > 0).
  virtual Curvatures principalCurvatures(const Point& x) const = 0;
  /// sqrt(sum k_i^2): the reference system's curvature magnitude for adaptivity (notes §4.7).
  double curvatureMagnitude(const Point& x) const { return principalCurvatures(x).norm(); }

  // ---- intrinsic distance: sampling entropy and neighbour search use these -------------------
  /// True when distance() is the Euclidean |a - b| (the optimizer then skips the calls below).
  virtual bool euclidean() const { return true; }
  /// Distance between two surface points; Euclidean here, geodesic for domains that know it.
  /// Not shorter than the Euclidean distance (the neighbour search takes its candidates within
  /// the Euclidean radius), up to the domain's interpolation error.
  virtual double distance(const Point& a, const Point& b) const { return (a - b).norm(); }
  /// grad_a (distance(a, b)^2 / 2), whose length is distance(a, b): a - b when Euclidean,
  /// d grad_a d for a geodesic distance. The sampling entropy's pair offset.
  virtual Point distanceOffset(const Point& a, const Point& b) const { return a - b; }
  /// The neighbour query: `found` holds the particles (rows of `positions`) within Euclidean
  /// distance `radius` of x, sorted by index; a domain with its own distance keeps those within
  /// distance() < radius and sets their distance (the order stays). Euclidean: unchanged.
  virtual void refineNeighbors(const Point& x, double radius, const PositionsD<D>& positions,
                               std::vector<Neighbor>& found) const {}
  /// Intrinsic distances that need the points located on a surface mesh (GeodesicSurfaceDomain):
  /// the optimizer then locates each particle once (locateKey), passes the keys to the keyed
  /// distanceOffset and does the refinement of the neighbour query itself; ParticleSystem's
  /// neighbour query leaves the Euclidean candidates unrefined (refineNeighbors is for others).
  virtual bool locatesPoints() const { return false; }
  /// Where x lies on the surface its distances are computed on (a face index), or -1 when it
  /// cannot be located (then the Euclidean offset is used for it). Domains that do not locate
  /// points return 0. Deterministic: a function of x only.
  virtual int locateKey(const Point& x) const { return 0; }
  /// locateKey with a hint (the key of a point near x, e.g. the particle's before a step): the
  /// hint when x lies on it, else locateKey(x). Deterministic: a function of x and the hint.
  virtual int locateKey(const Point& x, int hint) const { return locateKey(x); }
  /// For located points: a point S and unit normal n with distanceOffset(a', keyA, b, keyB) =
  /// chordBlend(a', b, (I - n n^T)(a' - S)) for every a' located on keyA (a virtual source in keyA's plane), so a
  /// caller can move a' inside keyA without recomputing the distance. False when the domain's
  /// distance has no such form (then call distanceOffset) or the pair is beyond the range.
  virtual bool distanceSource(const Point& a, int keyA, const Point& b, int keyB, Point& source,
                              Point& planeNormal) const {
    return false;
  }
  /// The pair offset a domain with a table of intrinsic distances uses, from the table's offset
  /// `tableOffset` of a and b (the distanceSource form or the keyed distanceOffset before this
  /// step): GeodesicSurfaceDomain returns the chord a - b where the table's distance is within
  /// its interpolation error of the chord (see GeodesicDomainOptions::chordTolerance). Default:
  /// tableOffset.
  virtual Point chordBlend(const Point& a, const Point& b, const Point& tableOffset) const {
    (void)a;
    (void)b;
    return tableOffset;
  }
  /// distanceOffset for located points (keys from locateKey, both >= 0). An infinite vector when
  /// the pair is farther than intrinsicRange() (not known). Default: the unkeyed form.
  virtual Point distanceOffset(const Point& a, int keyA, const Point& b, int keyB) const {
    return distanceOffset(a, b);
  }
  /// Intrinsic distances are complete up to this distance: a pair closer than it is never
  /// reported as unknown. The optimizer cuts a particle's neighbourhood at it; a particle with
  /// no neighbour within it uses Euclidean distances for that update (early split rounds with
  /// few particles). +infinity by default.
  virtual double intrinsicRange() const { return std::numeric_limits<double>::infinity(); }

  /// Inside the sampled region (image bounds and narrow band for implicit domains).
  virtual bool isInside(const Point& x) const = 0;
  /// Largest t in [0, 1] with x + t*step inside (isInside); 0 when no such t > 0 is found.
  virtual double clampStep(const Point& x, const Point& step) const = 0;
  /// A deterministic valid surface point (inside, constraints satisfied) to start splitting
  /// from. Throws NumericalError when the surface has none.
  virtual Point firstParticle() const = 0;
  /// Points on the surface (valid under the constraints) that cover it at about the domain's
  /// resolution, in a fixed order; at most maxCount (an even subsample of all). Used to measure
  /// how well particles cover the surface (pssm/Optimize/Coverage.h).
  virtual std::vector<Point> surfaceSamples(std::size_t maxCount) const = 0;
  /// Axis-aligned bounding box of the sampled region (physical).
  virtual Point lowerBound() const = 0;
  virtual Point upperBound() const = 0;
  /// Characteristic length: the smallest voxel spacing (image) or mean edge length (mesh).
  virtual double spacing() const = 0;

  const ConstraintSet<D>& constraints() const { return constraints_; }
  void setConstraints(ConstraintSet<D> c) { constraints_ = std::move(c); }
  /// isInside(x) and no constraint violated.
  bool isValid(const Point& x) const { return isInside(x) && !constraints_.isViolated(x); }
  /// Virtual particles of the boundary repulsion (dissertation Ch. 3), `out` cleared first: the
  /// constraints' closest points (ConstraintSet::virtualParticles). Virtual: a domain with edges
  /// of its own (an open mesh) adds its nearest boundary point.
  virtual void virtualParticles(const Point& x, double maxDistance, std::vector<Point>& out) const {
    constraints_.virtualParticles(x, maxDistance, out);
  }
  /// False when virtualParticles never returns a point (the optimizer then skips it).
  virtual bool hasVirtualParticles() const { return !constraints_.empty(); }

  /// Move a surface particle by `step` (new = x + step, then projected): the step is first cut by
  /// the constraint limiter (never crossing a boundary), then by clampStep (never leaving the
  /// image or band); the projected result must be valid, else the step is halved (at most 4
  /// tries) and finally the particle stays at x with status Rejected. Never throws for numerical
  /// reasons. Constraints and positions are both in the domain's local coordinates.
  /// Virtual: a mesh domain walks across faces instead.
  virtual StepResult<D> move(const Point& x, const Point& step) const;

private:
  ConstraintSet<D> constraints_;
};

extern template class SurfaceDomain<2>;
extern template class SurfaceDomain<3>;

}  // namespace pssm
