#pragma once
// Analytic shapes of the synthetic cohorts as implicit functions: value(p) < 0 inside, > 0
// outside, 0 on the surface, and close to a signed distance near the surface (exact for sphere
// and torus, exact outside the solid for box-bump; a scaled level function for ellipsoids and the
// coffee bean) so that marching cubes interpolates vertices close to the analytic surface.
#include <memory>
#include <vector>

#include "pssm/Common/Types.h"

namespace pssm::generate {

template <unsigned D>
class ImplicitShape {
public:
  virtual ~ImplicitShape() = default;
  virtual double value(const Point<D>& p) const = 0;
  /// Axis-aligned bounding box of the solid.
  virtual Point<D> lower() const = 0;
  virtual Point<D> upper() const = 0;
};

/// Ellipsoid (x-c)^T diag(1/r^2) (x-c) <= 1; value = (|(x-c)/r| - 1) * min(r).
/// With equal radii this is the exact signed distance of a sphere.
class Ellipsoid : public ImplicitShape<3> {
public:
  Ellipsoid(const Vector3& center, const Vector3& radii);
  double value(const Point<3>& p) const override;
  Point<3> lower() const override { return center_ - radii_; }
  Point<3> upper() const override { return center_ + radii_; }
  const Vector3& center() const { return center_; }
  const Vector3& radii() const { return radii_; }

private:
  Vector3 center_, radii_;
};

/// Torus around the z axis through `center`: tube radius r around the circle of radius R.
/// value = sqrt((sqrt(x^2+y^2) - R)^2 + z^2) - r (exact signed distance).
class Torus : public ImplicitShape<3> {
public:
  Torus(const Vector3& center, double R, double r);
  double value(const Point<3>& p) const override;
  Point<3> lower() const override;
  Point<3> upper() const override;
  /// Point at angle theta around the z axis and phi around the tube.
  Vector3 point(double theta, double phi) const;

private:
  Vector3 center_;
  double R_, r_;
};

/// Axis-aligned box (half extents h, centred at c) united with a ball of radius rho whose centre
/// lies on the top face (last coordinate = c + h): a contour with one bump in 2D, a box with one
/// bump in 3D. value = min(boxDistance, ballDistance).
template <unsigned D>
class BoxBump : public ImplicitShape<D> {
public:
  BoxBump(const Point<D>& center, const Point<D>& halfExtents, const Point<D>& bumpCenter, double bumpRadius);
  double value(const Point<D>& p) const override;
  Point<D> lower() const override;
  Point<D> upper() const override;
  const Point<D>& center() const { return center_; }
  const Point<D>& halfExtents() const { return half_; }
  const Point<D>& bumpCenter() const { return bump_; }
  double bumpRadius() const { return rho_; }

private:
  Point<D> center_, half_, bump_;
  double rho_;
};

/// A large ellipsoid minus one or more smaller ellipsoidal slots (constructive solid geometry):
/// value = max(big(p), -slot_1(p), -slot_2(p), ...).
class SlottedEllipsoid : public ImplicitShape<3> {
public:
  SlottedEllipsoid(Ellipsoid body, std::vector<Ellipsoid> slots);
  double value(const Point<3>& p) const override;
  Point<3> lower() const override { return body_.lower(); }
  Point<3> upper() const override { return body_.upper(); }
  const Ellipsoid& body() const { return body_; }
  const std::vector<Ellipsoid>& slots() const { return slots_; }

private:
  Ellipsoid body_;
  std::vector<Ellipsoid> slots_;
};

/// Axis of one finger of a FingeredPalm, in the x-y plane: it starts at `base`, leaves in the
/// direction at angle `angle` (radians from +y, counterclockwise positive: (-sin, cos)) and turns
/// uniformly by `curl` radians over its arc length `length` (a segment for curl = 0, else a
/// circular arc of curvature curl / length). The finger is the set within `radius` of the axis.
struct FingerAxis {
  Vector2 base = Vector2::Zero();
  double angle = 0, curl = 0, length = 1, radius = 1;

  double curvature() const { return curl / length; }
  /// Direction angle at arc length t.
  double angleAt(double t) const { return angle + curvature() * t; }
  /// Unit tangent (-sin, cos) and right normal (cos, sin) of the direction at arc length t.
  Vector2 tangent(double t) const;
  Vector2 rightNormal(double t) const;
  /// Axis point at arc length t in [0, length].
  Vector2 point(double t) const;
  /// Distance from (xy, z) to the axis curve (z: offset from the axis plane; 0 in 2D).
  double distance(const Vector2& xy, double z) const;
};

/// A palm with fingers (an articulated, hand-like shape). Palm: the points within `rounding` of
/// the box of half extents `palmHalf - rounding` around `center` (2D: a rounded rectangle; 3D
/// with rounding = the half thickness: a slab with a fully rounded rim). Fingers: one FingerAxis
/// each (world coordinates, axis plane z = center z). value = min_i smin_k(palm, finger_i), with
/// the polynomial smooth minimum smin_k(a, b) = min(a, b) - h^2 k / 4, h = max(k - |a - b|, 0) / k
/// (k = `blend`; k = 0 is the plain union). Fingers are blended with the palm only, not with
/// each other. Palm and fingers are exact signed distances; the blend keeps |grad| <= 1.
template <unsigned D>
class FingeredPalm : public ImplicitShape<D> {
public:
  FingeredPalm(const Point<D>& center, const Point<D>& palmHalf, double rounding, std::vector<FingerAxis> fingers,
               double blend);
  double value(const Point<D>& p) const override;
  Point<D> lower() const override { return lower_; }
  Point<D> upper() const override { return upper_; }
  double palmValue(const Point<D>& p) const;
  double fingerValue(std::size_t i, const Point<D>& p) const;
  const Point<D>& center() const { return center_; }
  const Point<D>& palmHalf() const { return half_; }
  double rounding() const { return rounding_; }
  double blend() const { return blend_; }
  const std::vector<FingerAxis>& fingers() const { return fingers_; }

private:
  Point<D> center_, half_, lower_, upper_;
  double rounding_, blend_;
  std::vector<FingerAxis> fingers_;
};

/// Polynomial smooth minimum of radius k (k <= 0: plain min).
double smoothMin(double a, double b, double k);

/// n directions on the unit sphere by the Fibonacci (golden-angle) lattice; row k is the same
/// unit vector for every call with the same n (the fixed parameter values of ground truth).
PointMatrix fibonacciSphere(int n, bool upperHemisphereOnly = false);

}  // namespace pssm::generate
