#pragma once
// Test shapes voxelized analytically on arbitrary grids (spacing, origin, direction), header-only.
#include <cmath>
#include <functional>

#include <itkImageRegionIteratorWithIndex.h>

#include "pssm/IO/ImageIO.h"

namespace pssm::test {

struct GridSpec {
  double origin[3] = {0, 0, 0};
  double spacing[3] = {1, 1, 1};
  unsigned size[3] = {32, 32, 32};
  double rotationZDegrees = 0;  ///< direction = rotation about z
};

/// Implicit function: negative inside (physical coordinates).
using Implicit = std::function<double(double, double, double)>;

/// A zero image of D dimensions; the direction rotates the x-y plane by `rotationDegrees`.
template <unsigned D>
typename FloatImage<D>::Pointer zeroImage(const double* origin, const double* spacing, const unsigned* size,
                                          double rotationDegrees) {
  auto img = FloatImage<D>::New();
  typename FloatImage<D>::RegionType region;
  typename FloatImage<D>::PointType o;
  typename FloatImage<D>::SpacingType sp;
  for (unsigned d = 0; d < D; ++d) {
    region.SetSize(d, size[d]);
    o[d] = origin[d];
    sp[d] = spacing[d];
  }
  typename FloatImage<D>::DirectionType dir;
  dir.SetIdentity();
  const double a = rotationDegrees * M_PI / 180;
  dir(0, 0) = std::cos(a);
  dir(0, 1) = -std::sin(a);
  dir(1, 0) = std::sin(a);
  dir(1, 1) = std::cos(a);
  img->SetRegions(region);
  img->SetOrigin(o);
  img->SetSpacing(sp);
  img->SetDirection(dir);
  img->Allocate();
  img->FillBuffer(0.0f);
  return img;
}

inline FloatImage3::Pointer emptyImage(const GridSpec& g) {
  return zeroImage<3>(g.origin, g.spacing, g.size, g.rotationZDegrees);
}

/// 0/1 image: `value` where f < 0 at the voxel centre.
inline FloatImage3::Pointer voxelize(const GridSpec& g, const Implicit& f, float value = 1.0f) {
  auto img = emptyImage(g);
  itk::ImageRegionIteratorWithIndex<FloatImage3> it(img, img->GetLargestPossibleRegion());
  FloatImage3::PointType p;
  for (; !it.IsAtEnd(); ++it) {
    img->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    if (f(p[0], p[1], p[2]) < 0) it.Set(value);
  }
  return img;
}

/// Approximate signed distance to an axis-aligned ellipsoid (exact on spheres; first order near the surface).
inline Implicit ellipsoid(double cx, double cy, double cz, double a, double b, double c) {
  return [=](double x, double y, double z) {
    const double u = (x - cx) / a, v = (y - cy) / b, w = (z - cz) / c;
    const double F = u * u + v * v + w * w - 1;
    const double gx = 2 * u / a, gy = 2 * v / b, gz = 2 * w / c;
    const double gn = std::sqrt(gx * gx + gy * gy + gz * gz);
    return gn > 0 ? F / gn : -std::min({a, b, c});
  };
}

inline Implicit sphere(double cx, double cy, double cz, double r) {
  return [=](double x, double y, double z) {
    return std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz)) - r;
  };
}

/// Two-slot coffee bean (after the dissertation's proof-of-concept shapes): a large ellipsoid
/// (semi-axes A, B, C) with two flat-bottomed slots of half width `slotHalfWidth` centred at
/// x = +-slotOffset, cut from the top across the full y extent down to z = -C + floor, leaving a thin
/// floor under each slot.
inline Implicit twoSlotBean(double A, double B, double C, double slotHalfWidth, double slotOffset, double floor) {
  const Implicit body = ellipsoid(0, 0, 0, A, B, C);
  const double bottom = -C + floor;
  auto slot = [=](double x, double z, double xs) { return std::max(std::abs(x - xs) - slotHalfWidth, bottom - z); };
  return [=](double x, double y, double z) {
    return std::max({body(x, y, z), -slot(x, z, -slotOffset), -slot(x, z, slotOffset)});
  };
}

}  // namespace pssm::test
