#pragma once
// A domain added from outside the library, as a new capability would add one: a sphere with its
// great-circle (geodesic) distance, all analytic. It exercises the extension points of
// SurfaceDomain (euclidean/distance/distanceOffset/refineNeighbors, virtual move) in tests.
#include <Eigen/Geometry>
#include <cmath>

#include "pssm/Particles/SurfaceDomain.h"

namespace pssm::test {

class GeodesicSphereDomain final : public SurfaceDomain<3> {
public:
  explicit GeodesicSphereDomain(double radius, Point center = Point::Zero()) : r_(radius), c_(center) {}

  bool tryProject(const Point& x, Point& out) const override {
    const Point v = x - c_;
    if (!(v.norm() > 0)) return false;
    out = c_ + r_ * v.normalized();
    return true;
  }
  Point normal(const Point& x) const override { return (x - c_).normalized(); }
  Mat normalJacobian(const Point& x) const override {
    const Point n = normal(x);
    return (Mat::Identity() - n * n.transpose()) / (x - c_).norm();
  }
  Curvatures principalCurvatures(const Point&) const override { return Curvatures::Constant(1.0 / r_); }
  bool isInside(const Point& x) const override { return ((x - c_).cwiseAbs().array() <= 1.5 * r_).all(); }
  double clampStep(const Point& x, const Point& step) const override { return isInside(x + step) ? 1.0 : 0.0; }
  Point firstParticle() const override { return c_ + r_ * Point::UnitX(); }
  std::vector<Point> surfaceSamples(std::size_t maxCount) const override {
    std::vector<Point> out;  // Fibonacci sphere
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (std::size_t k = 0; k < maxCount; ++k) {
      const double z = 1.0 - 2.0 * (double(k) + 0.5) / double(maxCount), rho = std::sqrt(1.0 - z * z);
      out.push_back(c_ + r_ * Point(rho * std::cos(golden * double(k)), rho * std::sin(golden * double(k)), z));
    }
    return out;
  }
  Point lowerBound() const override { return c_ - Point::Constant(1.5 * r_); }
  Point upperBound() const override { return c_ + Point::Constant(1.5 * r_); }
  double spacing() const override { return r_ / 20.0; }

  bool euclidean() const override { return false; }
  /// Great-circle distance r * theta.
  double distance(const Point& a, const Point& b) const override { return r_ * angle(a, b); }
  /// d grad_a d = -r theta (v - cos(theta) u) / sin(theta), u, v the unit directions of a and b.
  Point distanceOffset(const Point& a, const Point& b) const override {
    const Point u = (a - c_).normalized(), v = (b - c_).normalized();
    const double th = angle(a, b), s = std::sin(th);
    if (!(s > 1e-12)) return a - b;  // coincident (or antipodal) points: the chord
    return -r_ * th * (v - std::cos(th) * u) / s;
  }
  void refineNeighbors(const Point& x, double radius, const PositionsD<3>& positions,
                       std::vector<Neighbor>& found) const override {
    std::size_t kept = 0;
    for (const Neighbor& nb : found) {
      const double d = distance(x, positions.row(nb.index).transpose());
      if (d < radius) found[kept++] = {nb.index, d};
    }
    found.resize(kept);
    ++refineCalls;
  }
  mutable long refineCalls = 0;

private:
  double angle(const Point& a, const Point& b) const {
    const double cs = (a - c_).normalized().dot((b - c_).normalized());
    return std::acos(std::max(-1.0, std::min(1.0, cs)));
  }
  double r_;
  Point c_;
};

}  // namespace pssm::test
