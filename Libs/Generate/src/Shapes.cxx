#include "pssm/Generate/Shapes.h"

#include <algorithm>
#include <cmath>

namespace pssm::generate {

Ellipsoid::Ellipsoid(const Vector3& center, const Vector3& radii) : center_(center), radii_(radii) {}

double Ellipsoid::value(const Point<3>& p) const {
  const double q = (p - center_).cwiseQuotient(radii_).norm();
  return (q - 1.0) * radii_.minCoeff();
}

Torus::Torus(const Vector3& center, double R, double r) : center_(center), R_(R), r_(r) {}

double Torus::value(const Point<3>& p) const {
  const Vector3 d = p - center_;
  const double ring = std::hypot(d.x(), d.y()) - R_;
  return std::hypot(ring, d.z()) - r_;
}

Point<3> Torus::lower() const { return center_ - Vector3(R_ + r_, R_ + r_, r_); }
Point<3> Torus::upper() const { return center_ + Vector3(R_ + r_, R_ + r_, r_); }

Vector3 Torus::point(double theta, double phi) const {
  const double w = R_ + r_ * std::cos(phi);
  return center_ + Vector3(w * std::cos(theta), w * std::sin(theta), r_ * std::sin(phi));
}

template <unsigned D>
BoxBump<D>::BoxBump(const Point<D>& center, const Point<D>& halfExtents, const Point<D>& bumpCenter, double bumpRadius)
    : center_(center), half_(halfExtents), bump_(bumpCenter), rho_(bumpRadius) {}

template <unsigned D>
double BoxBump<D>::value(const Point<D>& p) const {
  const Point<D> q = (p - center_).cwiseAbs() - half_;
  const double box = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  const double ball = (p - bump_).norm() - rho_;
  return std::min(box, ball);
}

template <unsigned D>
Point<D> BoxBump<D>::lower() const {
  return (center_ - half_).cwiseMin(bump_ - Point<D>::Constant(rho_));
}

template <unsigned D>
Point<D> BoxBump<D>::upper() const {
  return (center_ + half_).cwiseMax(bump_ + Point<D>::Constant(rho_));
}

template class BoxBump<2>;
template class BoxBump<3>;

SlottedEllipsoid::SlottedEllipsoid(Ellipsoid body, std::vector<Ellipsoid> slots)
    : body_(std::move(body)), slots_(std::move(slots)) {}

double SlottedEllipsoid::value(const Point<3>& p) const {
  double v = body_.value(p);
  for (const auto& s : slots_) v = std::max(v, -s.value(p));
  return v;
}

PointMatrix fibonacciSphere(int n, bool upperHemisphereOnly) {
  PointMatrix u(n, 3);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) / n;
    const double z = upperHemisphereOnly ? 1.0 - t : 1.0 - 2.0 * t;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double a = golden * k;
    u(k, 0) = rho * std::cos(a);
    u(k, 1) = rho * std::sin(a);
    u(k, 2) = z;
  }
  return u;
}

}  // namespace pssm::generate
