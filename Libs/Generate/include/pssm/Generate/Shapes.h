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

/// n directions on the unit sphere by the Fibonacci (golden-angle) lattice; row k is the same
/// unit vector for every call with the same n (the fixed parameter values of ground truth).
PointMatrix fibonacciSphere(int n, bool upperHemisphereOnly = false);

}  // namespace pssm::generate
