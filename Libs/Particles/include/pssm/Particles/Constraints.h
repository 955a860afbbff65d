#pragma once
// Geometric boundaries of open surfaces (dissertation Ch. 3; notes §4.12): cutting planes and
// spheres. Every primitive has a signed distance that is > 0 on the kept side and < 0 on the
// removed side; a point violates a primitive when its signed distance is < 0.
//
// Conventions (same as the reference system):
//  - plane from three points p0, p1, p2 (the XML's 9 numbers per plane): n = (p1-p0) x (p2-p0)
//    normalized (vtkTriangle::ComputeNormal gives the same orientation); the point is the
//    centroid of the three; kept side n.(x - p) >= 0.
//  - sphere (centre c, signed radius r): r < 0 keeps the inside (|x-c| <= |r|), r > 0 keeps the
//    outside (|x-c| >= r).
// See docs/algorithms/constraints.md.
#include <vector>

#include "pssm/Particles/Geometry.h"

namespace pssm {

template <unsigned D>
struct PlaneConstraint {
  PointD<D> point = PointD<D>::Zero();   ///< a point on the plane
  PointD<D> normal = PointD<D>::Zero();  ///< unit normal toward the kept side

  /// Throws InvalidArgument when the normal is (nearly) zero.
  static PlaneConstraint fromPointNormal(const PointD<D>& point, const PointD<D>& normal);
  double signedDistance(const PointD<D>& x) const { return normal.dot(x - point); }
  /// Gradient of signedDistance (the normal).
  PointD<D> gradient(const PointD<D>&) const { return normal; }
  PointD<D> closestPoint(const PointD<D>& x) const { return x - signedDistance(x) * normal; }
};

/// The reference format: three points of a 3D plane. Throws InvalidArgument if collinear.
PlaneConstraint<3> planeFromThreePoints(const PointD<3>& p0, const PointD<3>& p1,
                                        const PointD<3>& p2);

template <unsigned D>
struct SphereConstraint {
  PointD<D> center = PointD<D>::Zero();
  double radius = 1.0;      ///< > 0
  bool keepInside = false;  ///< true for a negative radius in the reference format

  /// Reference format: r < 0 keeps the inside, r > 0 the outside. Throws InvalidArgument for r = 0.
  static SphereConstraint fromSignedRadius(const PointD<D>& center, double signedRadius);
  double signedDistance(const PointD<D>& x) const;
  /// Unit vector along which signedDistance increases fastest (at the centre: +e0).
  PointD<D> gradient(const PointD<D>& x) const;
  /// Closest point on the sphere (at the centre: center + radius*e0).
  PointD<D> closestPoint(const PointD<D>& x) const;
};

/// All primitives of one domain. Empty set: nothing is ever violated.
template <unsigned D>
class ConstraintSet {
public:
  std::vector<PlaneConstraint<D>> planes;
  std::vector<SphereConstraint<D>> spheres;

  bool empty() const { return planes.empty() && spheres.empty(); }
  std::size_t size() const { return planes.size() + spheres.size(); }

  /// Any primitive with signedDistance(x) < 0.
  bool isViolated(const PointD<D>& x) const { return minSignedDistance(x) < 0; }
  /// min over primitives of the signed distance (+infinity when empty).
  double minSignedDistance(const PointD<D>& x) const;
  /// Signed distance to primitive k (planes first, then spheres), k < size().
  double signedDistance(std::size_t k, const PointD<D>& x) const;
  /// Closest point on primitive k (planes first, then spheres).
  PointD<D> closestPoint(std::size_t k, const PointD<D>& x) const;

  /// Virtual particles for the Chapter 3 boundary repulsion: the closest point on every primitive
  /// whose |signed distance| is < maxDistance, appended to `out` (cleared first). Order: planes
  /// then spheres, in definition order (deterministic).
  void virtualParticles(const PointD<D>& x, double maxDistance, std::vector<PointD<D>>& out) const;

  /// Step limiter: the largest t in [0, 1] such that every point of the segment x + s*step,
  /// 0 <= s <= t, keeps signed distance >= margin on every primitive that x itself satisfies with
  /// distance >= margin; the crossing point is found exactly (linear for planes, quadratic for
  /// spheres) and the step is cut at `safety` (default 1/2) of the way to it. Primitives x already
  /// violates (or is within margin of) only restrict steps that decrease their distance further,
  /// so a particle can always move back. Returns 1 when the full step is safe.
  double limitStep(const PointD<D>& x, const PointD<D>& step, double margin = 0.0,
                   double safety = 0.5) const;
};

}  // namespace pssm
