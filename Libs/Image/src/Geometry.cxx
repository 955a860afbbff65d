#include "pssm/Image/Geometry.h"

#include <itkAffineTransform.h>
#include <itkIdentityTransform.h>
#include <itkImageRegionConstIteratorWithIndex.h>
#include <itkImageRegionIteratorWithIndex.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkNearestNeighborExtrapolateImageFunction.h>
#include <itkNearestNeighborInterpolateImageFunction.h>
#include <itkResampleImageFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pssm/Common/Exceptions.h"
#include "pssm/Image/LevelSet.h"

namespace pssm {

template <unsigned D>
using Vec = PhysVec<D>;

static double maxAbsDiff(const double* a, const double* b, unsigned n) {
  double m = 0;
  for (unsigned i = 0; i < n; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

template <unsigned D>
bool ImageGrid<D>::identityDirection(double tol) const {
  const auto id = identity();
  return maxAbsDiff(direction.data(), id.data(), D * D) <= tol;
}

template <unsigned D>
bool ImageGrid<D>::latticeAligned(const ImageGrid& other, double tol) const {
  if (!identityDirection() || !other.identityDirection()) return false;
  for (unsigned d = 0; d < D; ++d) {
    if (std::abs(spacing[d] - other.spacing[d]) > tol * spacing[d]) return false;
    const double k = (origin[d] - other.origin[d]) / spacing[d];
    if (std::abs(k - std::round(k)) > tol) return false;
  }
  return true;
}

template <unsigned D>
bool ImageGrid<D>::operator==(const ImageGrid& o) const {
  double scale = 1;
  for (unsigned d = 0; d < D; ++d) scale = std::max(scale, std::abs(origin[d]));
  return size == o.size && maxAbsDiff(origin.data(), o.origin.data(), D) <= 1e-9 * scale &&
         maxAbsDiff(spacing.data(), o.spacing.data(), D) <= 1e-12 * scale &&
         maxAbsDiff(direction.data(), o.direction.data(), D * D) <= 1e-12;
}

template <unsigned D>
ImageGrid<D> gridOf(const FloatImage<D>* image) {
  ImageGrid<D> g;
  const auto region = image->GetLargestPossibleRegion();
  typename FloatImage<D>::PointType p0;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), p0);
  for (unsigned r = 0; r < D; ++r) {
    g.origin[r] = p0[r];
    g.spacing[r] = image->GetSpacing()[r];
    g.size[r] = region.GetSize(r);
    for (unsigned c = 0; c < D; ++c) g.direction[r * D + c] = image->GetDirection()(r, c);
  }
  return g;
}

template <unsigned D>
ImageGrid<D> isotropicCoveringGrid(const ImageGrid<D>& input, double spacing) {
  if (!(spacing > 0)) throw InvalidArgument("resample: spacing must be positive");
  Vec<D> lo = ImageGrid<D>::filled(std::numeric_limits<double>::infinity()),
         hi = ImageGrid<D>::filled(-std::numeric_limits<double>::infinity());
  for (unsigned corner = 0; corner < (1u << D); ++corner) {
    Vec<D> idx;
    for (unsigned d = 0; d < D; ++d) idx[d] = (corner >> d & 1u) ? double(input.size[d] - 1) : 0.0;
    const Vec<D> p = input.physical(idx);
    for (unsigned d = 0; d < D; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  }
  ImageGrid<D> g;
  const double eps = 1e-6;
  for (unsigned d = 0; d < D; ++d) {
    const double first = std::floor(lo[d] / spacing + eps), last = std::ceil(hi[d] / spacing - eps);
    g.origin[d] = first * spacing;
    g.spacing[d] = spacing;
    g.size[d] = static_cast<std::size_t>(std::max(1.0, last - first + 1));
  }
  return g;
}

template <unsigned D>
static typename FloatImage<D>::Pointer resampleWith(const FloatImage<D>* image, const ImageGrid<D>& grid,
                                                   Interpolation interp, bool extrapolateNearest, float outsideValue,
                                                   const itk::Transform<double, D, D>* transform) {
  using Filter = itk::ResampleImageFilter<FloatImage<D>, FloatImage<D>, double>;
  auto f = Filter::New();
  f->SetInput(image);
  f->SetTransform(transform);
  if (interp == Interpolation::Nearest)
    f->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<FloatImage<D>, double>::New());
  else
    f->SetInterpolator(itk::LinearInterpolateImageFunction<FloatImage<D>, double>::New());
  if (extrapolateNearest) f->SetExtrapolator(itk::NearestNeighborExtrapolateImageFunction<FloatImage<D>, double>::New());
  f->SetDefaultPixelValue(outsideValue);
  typename FloatImage<D>::PointType origin;
  typename FloatImage<D>::SpacingType spacing;
  typename FloatImage<D>::SizeType size;
  typename FloatImage<D>::DirectionType dir;
  for (unsigned r = 0; r < D; ++r) {
    origin[r] = grid.origin[r];
    spacing[r] = grid.spacing[r];
    size[r] = grid.size[r];
    for (unsigned c = 0; c < D; ++c) dir(r, c) = grid.direction[r * D + c];
  }
  f->SetOutputOrigin(origin);
  f->SetOutputSpacing(spacing);
  f->SetOutputDirection(dir);
  f->SetSize(size);
  f->Update();
  typename FloatImage<D>::Pointer out = f->GetOutput();
  out->DisconnectPipeline();
  return out;
}

template <unsigned D>
typename FloatImage<D>::Pointer resample(const FloatImage<D>* image, const ImageGrid<D>& grid, Interpolation interp,
                                         bool extrapolateNearest, float outsideValue) {
  auto identity = itk::IdentityTransform<double, D>::New();
  return resampleWith<D>(image, grid, interp, extrapolateNearest, outsideValue, identity.GetPointer());
}

template <unsigned D>
typename FloatImage<D>::Pointer resampleAffine(const FloatImage<D>* image, const ImageGrid<D>& grid,
                                               const std::array<double, 16>& outputToInput, bool extrapolateNearest,
                                               float outsideValue) {
  auto t = itk::AffineTransform<double, D>::New();
  typename itk::AffineTransform<double, D>::MatrixType m;
  typename itk::AffineTransform<double, D>::OutputVectorType off;
  for (unsigned r = 0; r < D; ++r) {
    for (unsigned c = 0; c < D; ++c) m(r, c) = outputToInput[r * 4 + c];
    off[r] = outputToInput[r * 4 + 3];
  }
  t->SetMatrix(m);
  t->SetOffset(off);
  return resampleWith<D>(image, grid, Interpolation::Linear, extrapolateNearest, outsideValue, t.GetPointer());
}

template <unsigned D>
typename FloatImage<D>::Pointer resampleBinary(const FloatImage<D>* binary, const ImageGrid<D>& grid,
                                               int antialiasIterations, double antialiasMaxRms) {
  auto ls = antialias<D>(binary, antialiasIterations, antialiasMaxRms);
  // Antialias works in index units: on anisotropic voxels it can shrink the shape by up to half a
  // coarse voxel. Restore the binary's volume first (the level set is in voxel units).
  std::size_t count = 0;
  {
    const float* b = binary->GetBufferPointer();
    const std::size_t n = binary->GetLargestPossibleRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < n; ++i) count += b[i] != 0.0f;
  }
  double voxel = 1;
  for (unsigned d = 0; d < D; ++d) voxel *= binary->GetSpacing()[d];
  shiftToVolume<D>(ls.GetPointer(), double(count) * voxel, 1.0);
  auto out = resample<D>(ls.GetPointer(), grid, Interpolation::Linear, true);
  itk::ImageRegionIteratorWithIndex<FloatImage<D>> it(out, out->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) it.Set(it.Get() < 0.0f ? 1.0f : 0.0f);
  return out;
}

template <unsigned D>
typename FloatImage<D>::Pointer padImage(const FloatImage<D>* image, unsigned voxels, bool replicateEdge) {
  ImageGrid<D> g = gridOf<D>(image);
  const Vec<D> shift = ImageGrid<D>::filled(-double(voxels));
  g.origin = g.physical(shift);
  for (unsigned d = 0; d < D; ++d) g.size[d] += 2 * voxels;
  return resample<D>(image, g, Interpolation::Nearest, replicateEdge, 0.0f);
}

template <unsigned D>
typename FloatImage<D>::Pointer reflectAboutOrigin(const FloatImage<D>* image, unsigned axis) {
  if (axis >= D) throw InvalidArgument("reflect: axis out of range");
  const ImageGrid<D> g = gridOf<D>(image);
  if (!g.identityDirection()) throw InvalidArgument("reflect: the image must have identity direction (resample first)");
  auto out = FloatImage<D>::New();
  out->CopyInformation(image);
  typename FloatImage<D>::RegionType region;
  typename FloatImage<D>::PointType origin;
  for (unsigned d = 0; d < D; ++d) {
    region.SetSize(d, g.size[d]);
    region.SetIndex(d, 0);
    origin[d] = g.origin[d];
  }
  origin[axis] = -(g.origin[axis] + g.spacing[axis] * double(g.size[axis] - 1));
  out->SetOrigin(origin);
  out->SetRegions(region);
  out->Allocate();
  const auto inStart = image->GetLargestPossibleRegion().GetIndex();
  itk::ImageRegionIteratorWithIndex<FloatImage<D>> it(out, region);
  for (; !it.IsAtEnd(); ++it) {
    auto idx = it.GetIndex();
    idx[axis] = long(g.size[axis]) - 1 - idx[axis];
    for (unsigned d = 0; d < D; ++d) idx[d] += inStart[d];
    it.Set(image->GetPixel(idx));
  }
  return out;
}

template <unsigned D>
bool boundingBoxBelow(const FloatImage<D>* image, float level, Vec<D>& lo, Vec<D>& hi) {
  lo = ImageGrid<D>::filled(std::numeric_limits<double>::infinity());
  hi = ImageGrid<D>::filled(-std::numeric_limits<double>::infinity());
  bool any = false;
  itk::ImageRegionConstIteratorWithIndex<FloatImage<D>> it(image, image->GetLargestPossibleRegion());
  typename FloatImage<D>::PointType p;
  for (; !it.IsAtEnd(); ++it) {
    if (!(it.Get() < level)) continue;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    for (unsigned d = 0; d < D; ++d) {
      lo[d] = std::min(lo[d], double(p[d]));
      hi[d] = std::max(hi[d], double(p[d]));
    }
    any = true;
  }
  return any;
}

template <unsigned D>
bool centerOfMassBelow(const FloatImage<D>* image, float level, Vec<D>& com) {
  // Sum indices (exact in double for any realistic size), then map the mean index once.
  Vec<D> sum{};
  double n = 0;
  itk::ImageRegionConstIteratorWithIndex<FloatImage<D>> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) {
    if (!(it.Get() < level)) continue;
    const auto idx = it.GetIndex();
    for (unsigned d = 0; d < D; ++d) sum[d] += double(idx[d]);
    n += 1;
  }
  if (n == 0) return false;
  const auto start = image->GetLargestPossibleRegion().GetIndex();
  Vec<D> mean;
  for (unsigned d = 0; d < D; ++d) mean[d] = sum[d] / n - double(start[d]);
  com = gridOf<D>(image).physical(mean);
  return true;
}

#define PSSM_INSTANTIATE_GEOMETRY(D)                                                                          \
  template struct ImageGrid<D>;                                                                               \
  template ImageGrid<D> gridOf<D>(const FloatImage<D>*);                                                      \
  template ImageGrid<D> isotropicCoveringGrid<D>(const ImageGrid<D>&, double);                                \
  template FloatImage<D>::Pointer resample<D>(const FloatImage<D>*, const ImageGrid<D>&, Interpolation, bool, \
                                              float);                                                         \
  template FloatImage<D>::Pointer resampleBinary<D>(const FloatImage<D>*, const ImageGrid<D>&, int, double);  \
  template FloatImage<D>::Pointer padImage<D>(const FloatImage<D>*, unsigned, bool);                          \
  template FloatImage<D>::Pointer reflectAboutOrigin<D>(const FloatImage<D>*, unsigned);                      \
  template bool boundingBoxBelow<D>(const FloatImage<D>*, float, Vec<D>&, Vec<D>&);                           \
  template bool centerOfMassBelow<D>(const FloatImage<D>*, float, Vec<D>&);                                   \
  template FloatImage<D>::Pointer resampleAffine<D>(const FloatImage<D>*, const ImageGrid<D>&,                  \
                                                    const std::array<double, 16>&, bool, float);
PSSM_INSTANTIATE_GEOMETRY(2)
PSSM_INSTANTIATE_GEOMETRY(3)

}  // namespace pssm
