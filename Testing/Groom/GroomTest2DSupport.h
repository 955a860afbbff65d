#pragma once
// Helpers of the 2D Groom tests: analytic 2D shapes rasterized on arbitrary grids, and the distance
// of a groomed zero contour to the analytic shape.
#include <functional>

#include <itkImageRegionIteratorWithIndex.h>

#include "GroomTestSupport.h"
#include "pssm/Groom/Outline.h"

namespace pssm::test {

/// Implicit 2D shape: negative inside, physical coordinates.
using Shape2 = std::function<double(double, double)>;

struct Grid2 {
  double origin[2] = {0, 0};
  double spacing[2] = {1, 1};
  unsigned size[2] = {48, 48};
  double rotationDegrees = 0;
};

inline FloatImage2::Pointer rasterize(const Grid2& g, const Shape2& f, float value = 1.0f) {
  auto img = zeroImage<2>(g.origin, g.spacing, g.size, g.rotationDegrees);
  itk::ImageRegionIteratorWithIndex<FloatImage2> it(img, img->GetLargestPossibleRegion());
  FloatImage2::PointType p;
  for (; !it.IsAtEnd(); ++it) {
    img->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    if (f(p[0], p[1]) < 0) it.Set(value);
  }
  return img;
}

inline Shape2 disc(double cx, double cy, double r) {
  return [=](double x, double y) { return std::hypot(x - cx, y - cy) - r; };
}
/// Distance to an ellipse, first order (exact on circles).
inline Shape2 ellipse(double cx, double cy, double a, double b) {
  return [=](double x, double y) {
    const double u = (x - cx) / a, v = (y - cy) / b;
    const double gn = std::hypot(2 * u / a, 2 * v / b);
    return gn > 0 ? (u * u + v * v - 1) / gn : -std::min(a, b);
  };
}
inline Shape2 unite(Shape2 f, Shape2 g) {
  return [=](double x, double y) { return std::min(f(x, y), g(x, y)); };
}

struct Subject2 {
  Grid2 grid;
  Shape2 shape;
};

inline groom::GroomJob writeCohort2(const TempDir& dir, const std::vector<Subject2>& subjects) {
  return writeCohortOf(dir, subjects, [](const std::string& path, const Subject2& s) {
    writeImage<2>(path, rasterize(s.grid, s.shape).GetPointer());
  });
}

inline Grid2 grid2(double ox, double oy, unsigned nx, unsigned ny, double sx = 1, double sy = 1, double rot = 0) {
  Grid2 g;
  g.origin[0] = ox;
  g.origin[1] = oy;
  g.size[0] = nx;
  g.size[1] = ny;
  g.spacing[0] = sx;
  g.spacing[1] = sy;
  g.rotationDegrees = rot;
  return g;
}

/// An outline mapped through T (groomed -> original, acting on [x y 0 1]).
inline groom::Outline mapped(const groom::Outline& o, const Matrix4& T) {
  groom::Outline m = o;
  for (int i = 0; i < o.numPoints(); ++i) {
    const Eigen::Vector4d q = T * Eigen::Vector4d(o.V(i, 0), o.V(i, 1), 0, 1);
    m.V.row(i) << q[0], q[1];
  }
  return m;
}

/// Largest |f| over the points of the zero contour of `dt` mapped through T.
inline double contourDeviation(const FloatImage2* dt, const Matrix4& T, const Shape2& f, double* mean = nullptr) {
  const groom::Outline o = mapped(groom::extractOutline(dt, 0.0), T);
  double worst = 0, sum = 0;
  for (int i = 0; i < o.numPoints(); ++i) {
    const double e = std::abs(f(o.V(i, 0), o.V(i, 1)));
    worst = std::max(worst, e);
    sum += e;
  }
  if (mean) *mean = sum / o.numPoints();
  return worst;
}

}  // namespace pssm::test
