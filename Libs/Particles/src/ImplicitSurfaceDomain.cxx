#include "pssm/Particles/ImplicitSurfaceDomain.h"

#include <itkImageRegionConstIterator.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ImageIO.h"

namespace pssm {
namespace {

template <unsigned D>
ScalarGrid<D> gridFromImage(const FloatImage<D>& img) {
  ScalarGrid<D> g;
  const auto region = img.GetLargestPossibleRegion();
  for (unsigned a = 0; a < D; ++a) {
    g.size[a] = int(region.GetSize()[a]);
    g.spacing(a) = img.GetSpacing()[a];
    g.origin(a) = img.GetOrigin()[a];
    for (unsigned b = 0; b < D; ++b) g.direction(a, b) = img.GetDirection()(a, b);
  }
  g.values.resize(g.voxelCount());
  itk::ImageRegionConstIterator<FloatImage<D>> it(&img, region);  // axis 0 fastest
  for (std::size_t i = 0; !it.IsAtEnd(); ++it, ++i) g.values[i] = it.Get();
  return g;
}

/// The grid extended by `pad` voxels on every side, values extrapolated linearly from the two
/// outermost voxels along each axis in turn (corners get the separable extension).
template <unsigned D>
ScalarGrid<D> geometryOf(const ScalarGrid<D>& g) {
  ScalarGrid<D> out;
  out.size = g.size;
  out.spacing = g.spacing;
  out.origin = g.origin;
  out.direction = g.direction;
  return out;
}

template <unsigned D>
ScalarGrid<D> padLinearly(const ScalarGrid<D>& g, int pad) {
  ScalarGrid<D> cur;
  for (unsigned a = 0; a < D; ++a) {
    const ScalarGrid<D>& in = a == 0 ? g : cur;
    ScalarGrid<D> next = geometryOf(in);
    next.size[a] += 2 * pad;
    next.origin = in.origin - in.direction.col(a) * (pad * in.spacing(a));
    next.values.resize(next.voxelCount());
    std::size_t inner = 1;  // stride of axis a
    for (unsigned b = 0; b < a; ++b) inner *= std::size_t(in.size[b]);
    const std::size_t n = std::size_t(in.size[a]);
    const std::size_t m = n + 2 * std::size_t(pad);
    const std::size_t outer = in.voxelCount() / (inner * n);
    for (std::size_t o = 0; o < outer; ++o) {  // rows along axis a, contiguous inner runs
      const float* src = in.values.data() + o * inner * n;
      float* dst = next.values.data() + o * inner * m;
      for (std::size_t k = 0; k < m; ++k) {
        const long j = long(k) - pad;
        float* d = dst + k * inner;
        if (j >= 0 && j < long(n)) {
          std::copy(src + std::size_t(j) * inner, src + (std::size_t(j) + 1) * inner, d);
          continue;
        }
        // Linear extrapolation from the two outermost rows.
        const float* e0 = j < 0 ? src : src + (n - 1) * inner;
        const float* e1 = j < 0 ? src + inner : src + (n - 2) * inner;
        const double steps = j < 0 ? double(-j) : double(j - long(n) + 1);
        for (std::size_t i = 0; i < inner; ++i)
          d[i] = float(e0[i] + steps * (double(e0[i]) - double(e1[i])));
      }
    }
    cur = std::move(next);
  }
  return cur;
}

template <unsigned D>
typename itk::Image<float, D>::Pointer toItk(const ScalarGrid<D>& g) {
  using Image = itk::Image<float, D>;
  auto img = Image::New();
  typename Image::SizeType size;
  typename Image::SpacingType spacing;
  for (unsigned a = 0; a < D; ++a) {
    size[a] = itk::SizeValueType(g.size[a]);
    spacing[a] = g.spacing(a);
  }
  img->SetRegions(typename Image::RegionType(size));
  img->SetSpacing(spacing);
  img->Allocate();
  std::copy(g.values.begin(), g.values.end(), img->GetBufferPointer());  // axis 0 fastest
  return img;
}

/// In-place cubic B-spline prefilter of one line (Unser's recursive filter: pole z = sqrt(3)-2,
/// gain 6, mirror boundary; the causal start is truncated where z^k < 1e-10).
void prefilterLine(double* c, std::size_t n) {
  if (n < 2) return;
  const double z = std::sqrt(3.0) - 2.0;
  for (std::size_t k = 0; k < n; ++k) c[k] *= 6.0;
  const std::size_t horizon = std::size_t(std::ceil(std::log(1e-10) / std::log(std::abs(z))));
  if (horizon < n) {
    double zn = z, sum = c[0];
    for (std::size_t k = 1; k < horizon; ++k, zn *= z) sum += zn * c[k];
    c[0] = sum;
  } else {  // exact mirror-symmetric start for short lines
    double zn = z, z2n = std::pow(z, double(n - 1)), sum = c[0] + z2n * c[n - 1];
    const double iz = 1.0 / z;
    z2n *= z2n * iz;
    for (std::size_t k = 1; k + 1 < n; ++k, zn *= z, z2n *= iz) sum += (zn + z2n) * c[k];
    c[0] = sum / (1.0 - zn * zn);
  }
  for (std::size_t k = 1; k < n; ++k) c[k] += z * c[k - 1];
  c[n - 1] = (z / (z * z - 1.0)) * (z * c[n - 2] + c[n - 1]);
  for (std::size_t k = n - 1; k-- > 0;) c[k] = z * (c[k + 1] - c[k]);
}

/// Apply `f(line, n)` to every line of the grid along every axis in turn (separable filters);
/// lines are processed in double.
template <unsigned D, typename F>
void filterLines(ScalarGrid<D>& g, F f) {
  std::vector<double> line;
  for (unsigned a = 0; a < D; ++a) {
    std::size_t inner = 1;
    for (unsigned b = 0; b < a; ++b) inner *= std::size_t(g.size[b]);
    const std::size_t n = std::size_t(g.size[a]);
    const std::size_t outer = g.voxelCount() / (inner * n);
    line.resize(n);
    for (std::size_t o = 0; o < outer; ++o)
      for (std::size_t i = 0; i < inner; ++i) {
        float* v = g.values.data() + o * inner * n + i;
        for (std::size_t k = 0; k < n; ++k) line[k] = v[k * inner];
        f(line.data(), n);
        for (std::size_t k = 0; k < n; ++k) v[k * inner] = float(line[k]);
      }
  }
}

/// Cubic B-spline coefficients of the grid values (interpolating: the spline equals the values at
/// every voxel), same geometry.
template <unsigned D>
ScalarGrid<D> bsplineCoefficients(ScalarGrid<D> c) {
  filterLines(c, prefilterLine);
  return c;
}

/// Coefficients of the values smoothed by ITK's recursive Gaussian of physical width sigma.
template <unsigned D>
ScalarGrid<D> smoothedCoefficients(const ScalarGrid<D>& dt, double sigma) {
  using Image = itk::Image<float, D>;
  auto smooth = itk::SmoothingRecursiveGaussianImageFilter<Image, Image>::New();
  smooth->SetSigma(sigma);
  smooth->SetInput(toItk(dt));
  smooth->Update();
  ScalarGrid<D> s = geometryOf(dt);
  const float* out = smooth->GetOutput()->GetBufferPointer();
  s.values.assign(out, out + dt.values.size());
  return bsplineCoefficients<D>(std::move(s));
}

/// The interpolated values at the voxels: the coefficients filtered by the cubic B-spline's
/// integer samples (1, 4, 1)/6 along every axis (mirror boundary, as the prefilter).
template <unsigned D>
ScalarGrid<D> splineValuesAtVoxels(ScalarGrid<D> g) {
  std::vector<double> copy;
  filterLines(g, [&copy](double* line, std::size_t n) {
    copy.assign(line, line + n);
    for (std::size_t k = 0; k < n; ++k)
      line[k] = (copy[k > 0 ? k - 1 : 1] + 4 * copy[k] + copy[k + 1 < n ? k + 1 : n - 2]) / 6;
  });
  return g;
}

/// Cubic B-spline weights (and first/second derivatives) of the 4 coefficients around t in [0,1).
struct Weights {
  double w[3][4];  // [derivative order][tap]
  void set(double t) {
    const double s = 1 - t, t2 = t * t, t3 = t2 * t;
    w[0][0] = s * s * s / 6;
    w[0][1] = (3 * t3 - 6 * t2 + 4) / 6;
    w[0][2] = (-3 * t3 + 3 * t2 + 3 * t + 1) / 6;
    w[0][3] = t3 / 6;
    w[1][0] = -0.5 * s * s;
    w[1][1] = 1.5 * t2 - 2 * t;
    w[1][2] = -1.5 * t2 + t + 0.5;
    w[1][3] = 0.5 * t2;
    w[2][0] = s;
    w[2][1] = 3 * t - 2;
    w[2][2] = -3 * t + 1;
    w[2][3] = t;
  }
};

/// ITK's mirror boundary: index -k -> k, n-1+k -> n-1-k.
inline int mirror(int k, int n) {
  const int period = 2 * (n - 1);
  k = k % period;
  if (k < 0) k += period;
  return k < n ? k : period - k;
}

/// Value, gradient and Hessian of the cubic B-spline with coefficients `coeff` at physical x;
/// M maps physical offsets to continuous-index offsets.
template <unsigned D>
void evaluateSpline(const ScalarGrid<D>& coeff, const MatrixD<D>& M,
                    const PointD<D>& x, double* value, PointD<D>* gradient, MatrixD<D>* hessian) {
  using Point = PointD<D>;
  using Mat = MatrixD<D>;
  const Point u = M * (x - coeff.origin);
  Weights w[D];
  int idx[D][4];
  for (unsigned a = 0; a < D; ++a) {
    const double f = std::floor(u(a));
    w[a].set(u(a) - f);
    const int base = int(f) - 1;
    const int n = coeff.size[a];
    const bool interior = base >= 0 && base + 3 < n;
    for (int j = 0; j < 4; ++j) idx[a][j] = interior ? base + j : mirror(base + j, n);
  }
  // 2D is the 3D loop with a single z tap of weight (1, 0, 0): one code path for both.
  const float* c = coeff.values.data();
  const std::size_t sy = std::size_t(coeff.size[0]);
  const std::size_t sz = D == 3 ? sy * std::size_t(coeff.size[1]) : 0;
  const int nz = D == 3 ? 4 : 1;
  double v = 0, g3[3] = {0, 0, 0}, h3[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const bool wantG = gradient != nullptr || hessian != nullptr;
  const bool wantH = hessian != nullptr;
  for (int kz = 0; kz < nz; ++kz) {
    const std::size_t zoff = D == 3 ? std::size_t(idx[D - 1][kz]) * sz : 0;
    const double z0 = D == 3 ? w[D - 1].w[0][kz] : 1.0;
    const double z1 = D == 3 ? w[D - 1].w[1][kz] : 0.0;
    const double z2 = D == 3 ? w[D - 1].w[2][kz] : 0.0;
    for (int ky = 0; ky < 4; ++ky) {
      const float* row = c + zoff + std::size_t(idx[1][ky]) * sy;
      double r0 = 0, r1 = 0, r2 = 0;  // 1D sums along x for derivative orders 0, 1, 2
      for (int kx = 0; kx < 4; ++kx) {
        const double cv = row[idx[0][kx]];
        r0 += w[0].w[0][kx] * cv;
        r1 += w[0].w[1][kx] * cv;
        r2 += w[0].w[2][kx] * cv;
      }
      const double y0 = w[1].w[0][ky], y1 = w[1].w[1][ky], y2 = w[1].w[2][ky];
      v += r0 * y0 * z0;
      if (wantG) {
        g3[0] += r1 * y0 * z0;
        g3[1] += r0 * y1 * z0;
        g3[2] += r0 * y0 * z1;
      }
      if (wantH) {
        h3[0][0] += r2 * y0 * z0;
        h3[1][1] += r0 * y2 * z0;
        h3[2][2] += r0 * y0 * z2;
        h3[0][1] += r1 * y1 * z0;
        h3[0][2] += r1 * y0 * z1;
        h3[1][2] += r0 * y1 * z1;
      }
    }
  }
  Point gu;
  Mat hu;
  for (unsigned a = 0; a < D; ++a) {
    gu(a) = g3[a];
    for (unsigned b = a; b < D; ++b) hu(a, b) = hu(b, a) = h3[a][b];
  }
  if (value) *value = v;
  // Chain rule to physical coordinates: u = M (x - origin).
  if (gradient) *gradient = M.transpose() * gu;
  if (hessian) *hessian = M.transpose() * hu * M;
}

}  // namespace

template <unsigned D>
void ImplicitSurfaceDomain<D>::evaluate(const Point& x, double* value, Point* gradient,
                                        Mat* hessian) const {
  if (hessian) {
    evaluateSpline<D>(coeff_, indexFromPhysical_, x, value, gradient, hessian);
    return;
  }
  // A move asks for the same points several times (validity of the start, the clamp, the
  // projection's first and last point, validity of the result, its normal): the last two
  // points' value and gradient, per thread. The spline's value does not depend on whether the
  // gradient is asked for, so the answers are bit for bit those of a fresh evaluation.
  struct Entry {
    std::uint64_t serial = 0;
    Point x, gradient;
    double value = 0;
  };
  thread_local Entry memo[2];
  thread_local int newest = 0;
  for (const Entry& e : memo)
    if (e.serial == serial_ && e.x == x) {
      if (value) *value = e.value;
      if (gradient) *gradient = e.gradient;
      return;
    }
  newest ^= 1;
  Entry& e = memo[newest];
  evaluateSpline<D>(coeff_, indexFromPhysical_, x, &e.value, &e.gradient, nullptr);
  e.serial = serial_;
  e.x = x;
  if (value) *value = e.value;
  if (gradient) *gradient = e.gradient;
}

template <unsigned D>
ImplicitSurfaceDomain<D>::ImplicitSurfaceDomain(const std::string& dtPath,
                                                ImplicitDomainOptions options)
    : options_(std::move(options)) {
  const auto img = readImage<D>(dtPath);
  initialize(gridFromImage<D>(*img), dtPath);
}

template <unsigned D>
ImplicitSurfaceDomain<D>::ImplicitSurfaceDomain(const ScalarGrid<D>& dt,
                                                ImplicitDomainOptions options,
                                                const std::string& subject)
    : options_(std::move(options)) {
  initialize(dt, subject);
}

template <unsigned D>
ImplicitSurfaceDomain<D>::~ImplicitSurfaceDomain() = default;

template <unsigned D>
void ImplicitSurfaceDomain<D>::initialize(const ScalarGrid<D>& dt, const std::string& subject) {
  dt.validate(subject);
  if (!options_.firstParticleDirection.empty() && options_.firstParticleDirection.size() != D)
    throw InvalidArgument(subject + ": firstParticleDirection needs " + std::to_string(D) +
                          " components");
  if (!(options_.curvatureSmoothing >= 0))
    throw InvalidArgument(subject + ": curvature smoothing must be >= 0");
  if (!(options_.projectionTolerance > 0) || options_.maxNewtonIterations < 1)
    throw InvalidArgument(subject + ": projection tolerance and iterations must be positive");
  minSpacing_ = dt.spacing.minCoeff();
  band_ = options_.narrowBand > 0 ? options_.narrowBand * minSpacing_
                                  : std::numeric_limits<double>::infinity();
  indexFromPhysical_ = dt.spacing.cwiseInverse().asDiagonal() * dt.direction.inverse();

  // Zero crossings: voxels whose value changes sign toward the next voxel on some axis.
  std::array<std::size_t, D> stride{};
  stride[0] = 1;
  for (unsigned a = 1; a < D; ++a) stride[a] = stride[a - 1] * std::size_t(dt.size[a - 1]);
  std::array<int, D> k{};
  for (std::size_t i = 0; i < dt.values.size(); ++i) {
    bool crossing = false;
    for (unsigned a = 0; a < D && !crossing; ++a)
      if (k[a] + 1 < dt.size[a]) {
        const float v0 = dt.values[i], v1 = dt.values[i + stride[a]];
        crossing = (v0 <= 0) != (v1 <= 0);
      }
    if (crossing) crossings_.push_back(i);
    for (unsigned a = 0; a < D; ++a) {
      if (++k[a] < dt.size[a]) break;
      k[a] = 0;
    }
  }
  if (crossings_.empty())
    throw InvalidArgument(subject + ": the distance transform has no zero level set (no sign change)");

  // Bounding box of the image corners.
  lower_ = Point::Constant(std::numeric_limits<double>::infinity());
  upper_ = -lower_;
  for (unsigned corner = 0; corner < (1u << D); ++corner) {
    std::array<int, D> c{};
    for (unsigned a = 0; a < D; ++a) c[a] = (corner >> a) & 1u ? dt.size[a] - 1 : 0;
    const Point p = dt.physicalPoint(c);
    lower_ = lower_.cwiseMin(p);
    upper_ = upper_.cwiseMax(p);
  }
  geometry_ = dt;
  geometry_.values.clear();
  geometry_.values.shrink_to_fit();
  coeff_ = bsplineCoefficients<D>(padLinearly(dt, kPad));
  static std::atomic<std::uint64_t> serials{0};
  serial_ = ++serials;
}

template <unsigned D>
const ScalarGrid<D>& ImplicitSurfaceDomain<D>::curvatureCoefficients() const {
  if (!(options_.curvatureSmoothing > 0)) return coeff_;
  std::call_once(curvOnce_, [this] {
    curvCoeff_ = smoothedCoefficients<D>(splineValuesAtVoxels(coeff_),
                                         options_.curvatureSmoothing * minSpacing_);
  });
  return curvCoeff_;
}

template <unsigned D>
double ImplicitSurfaceDomain<D>::value(const Point& x) const {
  double v;
  evaluate(x, &v, nullptr, nullptr);
  return v;
}

template <unsigned D>
typename ImplicitSurfaceDomain<D>::Point ImplicitSurfaceDomain<D>::gradient(const Point& x) const {
  Point g;
  evaluate(x, nullptr, &g, nullptr);
  return g;
}

template <unsigned D>
typename ImplicitSurfaceDomain<D>::Mat ImplicitSurfaceDomain<D>::hessian(const Point& x) const {
  Mat h;
  evaluate(x, nullptr, nullptr, &h);
  return h;
}

template <unsigned D>
bool ImplicitSurfaceDomain<D>::tryProject(const Point& x, Point& out) const {
  const double tol = options_.projectionTolerance * minSpacing_;
  Point p = x;
  for (int it = 0; it <= options_.maxNewtonIterations; ++it) {
    if (!p.allFinite() || !isInsideImage(p)) return false;
    double f;
    Point g;
    evaluate(p, &f, &g, nullptr);
    if (std::abs(f) < tol) {
      out = p;
      return true;
    }
    const double g2 = g.squaredNorm();
    if (!(g2 > 1e-20)) return false;  // flat field: no direction to the surface
    p -= (f / g2) * g;
  }
  return false;
}

template <unsigned D>
bool ImplicitSurfaceDomain<D>::isInsideImage(const Point& x) const {
  const Point u = indexFromPhysical_ * (x - geometry_.origin);
  for (unsigned a = 0; a < D; ++a)
    if (!(u(a) >= 0 && u(a) <= double(geometry_.size[a] - 1))) return false;
  return true;
}

template <unsigned D>
bool ImplicitSurfaceDomain<D>::isInside(const Point& x) const {
  return isInsideImage(x) && std::abs(value(x)) < band_;
}

template <unsigned D>
double ImplicitSurfaceDomain<D>::clampStep(const Point& x, const Point& step) const {
  if (!isInside(x) || !step.allFinite()) return 0;
  // Image bounds are linear in the step: exact limit in continuous-index space.
  const Point u = indexFromPhysical_ * (x - geometry_.origin);
  const Point du = indexFromPhysical_ * step;
  double t = 1.0;
  for (unsigned a = 0; a < D; ++a) {
    const double hi = double(geometry_.size[a] - 1);
    if (u(a) + du(a) > hi) t = std::min(t, 0.999 * (hi - u(a)) / du(a));
    if (u(a) + du(a) < 0) t = std::min(t, 0.999 * u(a) / -du(a));
  }
  // The band is not linear: halve until the end point is inside.
  for (int i = 0; i < 30; ++i, t *= 0.5)
    if (isInside(x + t * step)) return t;
  return 0;
}

template <unsigned D>
typename ImplicitSurfaceDomain<D>::Point ImplicitSurfaceDomain<D>::normal(const Point& x) const {
  const Point g = gradient(x);
  const double len = g.norm();
  return len > 0 ? Point(g / len) : Point(Point::UnitX());
}

template <unsigned D>
typename ImplicitSurfaceDomain<D>::Mat ImplicitSurfaceDomain<D>::normalJacobian(const Point& x) const {
  Point g;
  Mat h;
  evaluate(x, nullptr, &g, &h);
  const double len = g.norm();
  if (!(len > 0)) return Mat::Zero();
  const Point n = g / len;
  return (Mat::Identity() - n * n.transpose()) * h / len;
}

template <unsigned D>
typename SurfaceDomain<D>::Curvatures ImplicitSurfaceDomain<D>::principalCurvatures(
    const Point& x) const {
  Point g;
  Mat h;
  evaluateSpline<D>(curvatureCoefficients(), indexFromPhysical_, x,
                    nullptr, &g, &h);
  const double len = g.norm();
  if (!(len > 0)) return Curvatures::Zero();
  const Point n = g / len;
  // Orthonormal tangent basis B (D x D-1); curvatures = eigenvalues of B^T H B / |grad phi|.
  Eigen::Matrix<double, int(D), int(D) - 1> B;
  if constexpr (D == 2) {
    B.col(0) = Point(-n(1), n(0));
  } else {
    const Point helper = std::abs(n(0)) < 0.9 ? Point(Point::UnitX()) : Point(Point::UnitY());
    const Point t1 = n.cross(helper).normalized();
    B.col(0) = t1;
    B.col(1) = n.cross(t1);
  }
  const Eigen::Matrix<double, int(D) - 1, int(D) - 1> G = B.transpose() * h * B / len;
  Curvatures k;
  if constexpr (D == 2) {
    k(0) = G(0, 0);
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(G, Eigen::EigenvaluesOnly);
    k(0) = es.eigenvalues()(1);
    k(1) = es.eigenvalues()(0);
  }
  return k;
}

template <unsigned D>
typename ImplicitSurfaceDomain<D>::Point ImplicitSurfaceDomain<D>::firstParticle() const {
  Point dir;
  if (options_.firstParticleDirection.empty()) {
    dir = Point::Ones().normalized();
  } else {
    for (unsigned a = 0; a < D; ++a) dir(a) = options_.firstParticleDirection[a];
    if (!(dir.norm() > 0)) dir = Point::Ones();
    dir.normalize();
  }
  // Candidates farthest along dir first; ties keep raster order (stable sort).
  std::vector<double> score(crossings_.size());
  std::array<int, D> k{};
  for (std::size_t c = 0; c < crossings_.size(); ++c) {
    std::size_t rest = crossings_[c];
    for (unsigned a = 0; a < D; ++a) {
      k[a] = int(rest % std::size_t(geometry_.size[a]));
      rest /= std::size_t(geometry_.size[a]);
    }
    score[c] = dir.dot(geometry_.physicalPoint(k) - geometry_.origin);  // exact under translation
  }
  std::vector<std::size_t> order(crossings_.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  for (std::size_t c : order) {
    std::size_t rest = crossings_[c];
    for (unsigned a = 0; a < D; ++a) {
      k[a] = int(rest % std::size_t(geometry_.size[a]));
      rest /= std::size_t(geometry_.size[a]);
    }
    Point p;
    if (tryProject(geometry_.physicalPoint(k), p) && this->isValid(p)) return p;
  }
  throw NumericalError("implicit surface domain: no zero-crossing point satisfies the constraints");
}

template <unsigned D>
std::vector<typename ImplicitSurfaceDomain<D>::Point> ImplicitSurfaceDomain<D>::surfaceSamples(std::size_t maxCount) const {
  const std::size_t n = crossings_.size(), take = std::min(n, std::max<std::size_t>(maxCount, 1));
  std::vector<Point> out;
  out.reserve(take);
  std::array<int, D> k{};
  for (std::size_t j = 0; j < take; ++j) {
    std::size_t rest = crossings_[j * n / take];
    for (unsigned a = 0; a < D; ++a) {
      k[a] = int(rest % std::size_t(geometry_.size[a]));
      rest /= std::size_t(geometry_.size[a]);
    }
    Point p;
    if (tryProject(geometry_.physicalPoint(k), p) && this->isValid(p)) out.push_back(p);
  }
  return out;
}

template class ImplicitSurfaceDomain<2>;
template class ImplicitSurfaceDomain<3>;

}  // namespace pssm
