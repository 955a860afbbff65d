#include "pssm/Particles/Constraints.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pssm/Common/Exceptions.h"

namespace pssm {

template <unsigned D>
PlaneConstraint<D> PlaneConstraint<D>::fromPointNormal(const PointD<D>& point,
                                                       const PointD<D>& normal) {
  const double len = normal.norm();
  if (!(len > 1e-12) || !point.allFinite())
    throw InvalidArgument("cutting plane: normal must be non-zero and the point finite");
  PlaneConstraint p;
  p.point = point;
  p.normal = normal / len;
  return p;
}

PlaneConstraint<3> planeFromThreePoints(const PointD<3>& p0, const PointD<3>& p1,
                                        const PointD<3>& p2) {
  const PointD<3> n = (p1 - p0).cross(p2 - p0);
  const double scale = std::max({(p1 - p0).norm(), (p2 - p0).norm(), 1e-300});
  if (!(n.norm() > 1e-9 * scale * scale))
    throw InvalidArgument("cutting plane: the three points are collinear");
  return PlaneConstraint<3>::fromPointNormal((p0 + p1 + p2) / 3.0, n);
}

template <unsigned D>
SphereConstraint<D> SphereConstraint<D>::fromSignedRadius(const PointD<D>& center,
                                                          double signedRadius) {
  if (signedRadius == 0 || !std::isfinite(signedRadius) || !center.allFinite())
    throw InvalidArgument("sphere constraint: radius must be non-zero and finite");
  SphereConstraint s;
  s.center = center;
  s.radius = std::abs(signedRadius);
  s.keepInside = signedRadius < 0;
  return s;
}

template <unsigned D>
double SphereConstraint<D>::signedDistance(const PointD<D>& x) const {
  const double r = (x - center).norm();
  return keepInside ? radius - r : r - radius;
}

template <unsigned D>
PointD<D> SphereConstraint<D>::gradient(const PointD<D>& x) const {
  const PointD<D> v = x - center;
  const double r = v.norm();
  const PointD<D> u = r > 0 ? PointD<D>(v / r) : PointD<D>(PointD<D>::UnitX());
  return keepInside ? PointD<D>(-u) : u;
}

template <unsigned D>
PointD<D> SphereConstraint<D>::closestPoint(const PointD<D>& x) const {
  const PointD<D> v = x - center;
  const double r = v.norm();
  const PointD<D> u = r > 0 ? PointD<D>(v / r) : PointD<D>(PointD<D>::UnitX());
  return center + radius * u;
}

template <unsigned D>
double ConstraintSet<D>::minSignedDistance(const PointD<D>& x) const {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& p : planes) m = std::min(m, p.signedDistance(x));
  for (const auto& s : spheres) m = std::min(m, s.signedDistance(x));
  return m;
}

template <unsigned D>
double ConstraintSet<D>::signedDistance(std::size_t k, const PointD<D>& x) const {
  return k < planes.size() ? planes[k].signedDistance(x)
                           : spheres.at(k - planes.size()).signedDistance(x);
}

template <unsigned D>
PointD<D> ConstraintSet<D>::closestPoint(std::size_t k, const PointD<D>& x) const {
  return k < planes.size() ? planes[k].closestPoint(x)
                           : spheres.at(k - planes.size()).closestPoint(x);
}

template <unsigned D>
void ConstraintSet<D>::virtualParticles(const PointD<D>& x, double maxDistance,
                                        std::vector<PointD<D>>& out) const {
  out.clear();
  for (std::size_t k = 0; k < size(); ++k)
    if (std::abs(signedDistance(k, x)) < maxDistance) out.push_back(closestPoint(k, x));
}

template <unsigned D>
double ConstraintSet<D>::limitStep(const PointD<D>& x, const PointD<D>& step, double margin,
                                   double safety) const {
  double t = 1.0;
  auto cut = [&](double crossing) {  // crossing: segment parameter where the margin is reached
    if (crossing < 1.0) t = std::min(t, safety * std::max(crossing, 0.0));
  };
  for (const auto& p : planes) {
    const double d0 = p.signedDistance(x);
    const double rate = p.normal.dot(step);
    if (rate >= 0) continue;  // moving away from (or along) the plane
    if (d0 <= margin) {
      t = 0;  // already within the margin: never move further in
      continue;
    }
    cut((d0 - margin) / -rate);
  }
  const double a = step.squaredNorm();
  if (a == 0) return t;
  for (const auto& s : spheres) {
    const PointD<D> v = x - s.center;
    const double b = v.dot(step);
    const double d0 = s.signedDistance(x);
    const double rate = s.keepInside ? -b : b;  // sign of d(signedDistance)/ds at s = 0
    if (d0 <= margin) {
      if (rate < 0) t = 0;
      continue;
    }
    // |v + s*step| = rho, rho = radius +- margin: a s^2 + 2 b s + c = 0.
    const double rho = s.keepInside ? s.radius - margin : s.radius + margin;
    const double c = v.squaredNorm() - rho * rho;
    const double disc = b * b - a * c;
    if (disc < 0) continue;  // the line misses the sphere
    const double sq = std::sqrt(disc);
    if (s.keepInside) {
      cut((-b + sq) / a);  // leaving the ball: the positive root
    } else if (b < 0) {
      cut((-b - sq) / a);  // entering the ball: the first root
    }
  }
  return t;
}

template struct PlaneConstraint<2>;
template struct PlaneConstraint<3>;
template struct SphereConstraint<2>;
template struct SphereConstraint<3>;
template class ConstraintSet<2>;
template class ConstraintSet<3>;

}  // namespace pssm
