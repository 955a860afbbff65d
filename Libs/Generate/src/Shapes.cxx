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

double smoothMin(double a, double b, double k) {
  if (!(k > 0)) return std::min(a, b);
  const double h = std::max(k - std::fabs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

Vector2 FingerAxis::tangent(double t) const {
  const double a = angleAt(t);
  return Vector2(-std::sin(a), std::cos(a));
}

Vector2 FingerAxis::rightNormal(double t) const {
  const double a = angleAt(t);
  return Vector2(std::cos(a), std::sin(a));
}

namespace {
// below this total turn a finger is a straight segment
constexpr double kStraight = 1e-12;
}  // namespace

Vector2 FingerAxis::point(double t) const {
  if (std::fabs(curl) < kStraight) return base + t * tangent(0);
  // centre of the arc o = base - n(0) / kappa; point = o + n(t) / kappa
  const double kappa = curvature();
  return base + (rightNormal(t) - rightNormal(0)) / kappa;
}

double FingerAxis::distance(const Vector2& xy, double z) const {
  if (std::fabs(curl) < kStraight) {
    const Vector2 d = tangent(0);
    const double t = std::clamp((xy - base).dot(d), 0.0, length);
    return std::hypot((xy - base - t * d).norm(), z);
  }
  const double kappa = curvature(), R = 1.0 / std::fabs(kappa);
  const Vector2 o = base - rightNormal(0) / kappa;
  const Vector2 w = xy - o;
  // arc points are o + n(t)/kappa: their direction from o has angle angleAt(t) (+pi if kappa < 0)
  const double phi = std::atan2(w.y(), w.x()) - (kappa < 0 ? M_PI : 0.0);
  const double delta = std::remainder(phi - angle, 2 * M_PI);
  const double t = delta / kappa;
  if (t >= 0 && t <= length) return std::hypot(w.norm() - R, z);
  const double d0 = std::hypot((xy - base).norm(), z), d1 = std::hypot((xy - point(length)).norm(), z);
  return std::min(d0, d1);
}

template <unsigned D>
FingeredPalm<D>::FingeredPalm(const Point<D>& center, const Point<D>& palmHalf, double rounding,
                              std::vector<FingerAxis> fingers, double blend)
    : center_(center), half_(palmHalf), rounding_(rounding), blend_(blend), fingers_(std::move(fingers)) {
  lower_ = center_ - half_;
  upper_ = center_ + half_;
  for (const auto& f : fingers_) {
    // axis samples padded by the radius and by more than the sagitta between samples
    const int n = 256;
    const double pad = f.radius + std::pow(f.length / n, 2) * std::fabs(f.curvature());
    for (int j = 0; j <= n; ++j) {
      const Vector2 a = f.point(f.length * j / n);
      for (unsigned k = 0; k < 2; ++k) {
        lower_[k] = std::min(lower_[k], a[k] - pad);
        upper_[k] = std::max(upper_[k], a[k] + pad);
      }
    }
    if (D == 3) {
      lower_[D - 1] = std::min(lower_[D - 1], center_[D - 1] - f.radius);
      upper_[D - 1] = std::max(upper_[D - 1], center_[D - 1] + f.radius);
    }
  }
  // the blend adds material only where min(palm, finger) <= k / 4
  lower_ -= Point<D>::Constant(0.25 * std::max(blend_, 0.0));
  upper_ += Point<D>::Constant(0.25 * std::max(blend_, 0.0));
}

template <unsigned D>
double FingeredPalm<D>::palmValue(const Point<D>& p) const {
  const Point<D> q = (p - center_).cwiseAbs() - (half_ - Point<D>::Constant(rounding_));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - rounding_;
}

template <unsigned D>
double FingeredPalm<D>::fingerValue(std::size_t i, const Point<D>& p) const {
  const FingerAxis& f = fingers_[i];
  const double z = D == 3 ? p[D - 1] - center_[D - 1] : 0.0;
  return f.distance(Vector2(p[0], p[1]), z) - f.radius;
}

template <unsigned D>
double FingeredPalm<D>::value(const Point<D>& p) const {
  const double palm = palmValue(p);
  double v = palm;
  for (std::size_t i = 0; i < fingers_.size(); ++i) v = std::min(v, smoothMin(palm, fingerValue(i, p), blend_));
  return v;
}

template class FingeredPalm<2>;
template class FingeredPalm<3>;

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
