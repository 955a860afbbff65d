#include "pssm/Image/LevelSet.h"

#include <itkAntiAliasBinaryImageFilter.h>
#include <itkImageRegionConstIterator.h>
#include <itkImageRegionIterator.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkReinitializeLevelSetImageFilter.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pssm/Common/Exceptions.h"

namespace pssm {

template <unsigned D>
static typename FloatImage<D>::Pointer mapped(const FloatImage<D>* image, float scale, float offset) {
  auto out = FloatImage<D>::New();
  out->CopyInformation(image);
  out->SetRegions(image->GetLargestPossibleRegion());
  out->Allocate();
  itk::ImageRegionConstIterator<FloatImage<D>> in(image, image->GetLargestPossibleRegion());
  itk::ImageRegionIterator<FloatImage<D>> o(out, out->GetLargestPossibleRegion());
  for (; !in.IsAtEnd(); ++in, ++o) o.Set(scale * in.Get() + offset);
  return out;
}

template <unsigned D>
typename FloatImage<D>::Pointer antialias(const FloatImage<D>* binary, int iterations, double maxRmsError) {
  if (iterations <= 0) throw InvalidArgument("antialias: iterations must be positive");
  using Filter = itk::AntiAliasBinaryImageFilter<FloatImage<D>, FloatImage<D>>;
  auto f = Filter::New();
  f->SetInput(binary);
  f->SetNumberOfIterations(static_cast<unsigned>(iterations));
  f->SetMaximumRMSError(maxRmsError);
  try {
    f->Update();
  } catch (const itk::ExceptionObject& e) {
    throw NumericalError(std::string("antialias failed: ") + e.GetDescription());
  }
  // ITK's output is positive inside; flip to ParticleSSM's negative-inside convention.
  return mapped<D>(f->GetOutput(), -1.0f, 0.0f);
}

template <unsigned D>
typename FloatImage<D>::Pointer binaryToLevelSet(const FloatImage<D>* binary) {
  return mapped<D>(binary, -1.0f, 0.5f);
}

template <unsigned D>
typename FloatImage<D>::Pointer signedDistance(const FloatImage<D>* levelSet, double isovalue) {
  // Near the surface (|d| < band): fast marching from the sub-voxel zero crossings (accurate to a
  // small fraction of a voxel). Far from it first-order fast marching drifts (about 8% short at 10
  // voxels inside a sphere) and is slow, so there the exact Euclidean distance to the nearest voxel
  // centre of the other side (Maurer) is used, minus half a voxel for the surface lying between centres.
  const auto sp = levelSet->GetSpacing();
  double h = sp[0], hmax = sp[0];
  for (unsigned d = 1; d < D; ++d) {
    h = std::min(h, double(sp[d]));
    hmax = std::max(hmax, double(sp[d]));
  }
  // Beyond the band the two fields differ by up to ~0.4 voxel, which makes a seam that a ridge
  // detector could see; 5 voxels keeps it outside the range where the feature size matters.
  const double band = std::max(3.0 * hmax, 5.0 * h);
  using Filter = itk::ReinitializeLevelSetImageFilter<FloatImage<D>>;
  auto f = Filter::New();
  f->SetInput(levelSet);
  f->SetLevelSetValue(isovalue);
  f->NarrowBandingOn();
  f->SetNarrowBandwidth(2 * (band + 2 * hmax));
  try {
    f->Update();
  } catch (const itk::ExceptionObject& e) {
    throw NumericalError(std::string("distance transform failed: ") + e.GetDescription());
  }
  // Exact Euclidean distance from each voxel to the nearest voxel centre of the other side: Maurer on
  // the inside mask gives it for outside voxels, on the outside mask for inside voxels.
  const std::size_t n = levelSet->GetLargestPossibleRegion().GetNumberOfPixels();
  const float* ls = levelSet->GetBufferPointer();
  bool anyInside = false, anyOutside = false;
  for (std::size_t i = 0; i < n; ++i) (ls[i] < isovalue ? anyInside : anyOutside) = true;
  if (!anyInside || !anyOutside) throw InvalidArgument("distance transform: the level set has no surface");
  auto distanceToSide = [&](bool inside) {
    using Mask = itk::Image<unsigned char, D>;
    auto mask = Mask::New();
    mask->CopyInformation(levelSet);
    mask->SetRegions(levelSet->GetLargestPossibleRegion());
    mask->Allocate();
    unsigned char* m = mask->GetBufferPointer();
    for (std::size_t i = 0; i < n; ++i) m[i] = (ls[i] < isovalue) == inside ? 1 : 0;
    using Maurer = itk::SignedMaurerDistanceMapImageFilter<Mask, FloatImage<D>>;
    auto maurer = Maurer::New();
    maurer->SetInput(mask);
    maurer->SetBackgroundValue(0);
    maurer->SetInsideIsPositive(false);
    maurer->SetSquaredDistance(false);
    maurer->SetUseImageSpacing(true);
    maurer->Update();
    typename FloatImage<D>::Pointer out = maurer->GetOutput();
    out->DisconnectPipeline();
    return out;
  };
  auto toInside = distanceToSide(true);    // > 0 on outside voxels
  auto toOutside = distanceToSide(false);  // > 0 on inside voxels
  auto out = toInside;
  float* o = out->GetBufferPointer();
  const float* oi = toOutside->GetBufferPointer();
  const float* near = f->GetOutput()->GetBufferPointer();
  const float half = float(0.5 * h);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(near[i]) < band) o[i] = near[i];
    else if (ls[i] < isovalue) o[i] = -(oi[i] - half);
    else o[i] = o[i] - half;
  }
  return out;
}

template <unsigned D>
typename FloatImage<D>::Pointer gaussianBlur(const FloatImage<D>* image, double sigma) {
  if (!(sigma > 0)) throw InvalidArgument("blur: sigma must be positive");
  using Filter = itk::SmoothingRecursiveGaussianImageFilter<FloatImage<D>, FloatImage<D>>;
  auto f = Filter::New();
  f->SetInput(image);
  f->SetSigma(sigma);  // physical units: the filter honours the image spacing
  f->Update();
  typename FloatImage<D>::Pointer out = f->GetOutput();
  out->DisconnectPipeline();
  return out;
}

template <unsigned D>
double interiorVolume(const FloatImage<D>* levelSet) {
  const auto sp = levelSet->GetSpacing();
  double voxel = 1, h = sp[0];
  for (unsigned d = 0; d < D; ++d) {
    voxel *= sp[d];
    h = std::min(h, double(sp[d]));
  }
  double sum = 0;
  itk::ImageRegionConstIterator<FloatImage<D>> it(levelSet, levelSet->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) sum += std::clamp(0.5 - double(it.Get()) / h, 0.0, 1.0);
  return sum * voxel;
}

/// Interior volume of `band + c` (voxels within 4 units of the surface) plus `deep` fully inside voxels.
static double shiftedVolume(const std::vector<float>& band, double deep, double c, double unit, double voxel) {
  double sum = deep;
  for (float v : band) sum += std::clamp(0.5 - (double(v) + c) / unit, 0.0, 1.0);
  return sum * voxel;
}

template <unsigned D>
static void splitBand(const FloatImage<D>* image, double band, std::vector<float>& near, double& deep) {
  const float* buf = image->GetBufferPointer();
  const std::size_t n = image->GetLargestPossibleRegion().GetNumberOfPixels();
  deep = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (buf[i] < -band) deep += 1;
    else if (buf[i] < band) near.push_back(buf[i]);
  }
}

template <unsigned D>
static double voxelVolumeOf(const FloatImage<D>* image) {
  double v = 1;
  for (unsigned d = 0; d < D; ++d) v *= image->GetSpacing()[d];
  return v;
}

template <unsigned D>
double levelSetVolume(const FloatImage<D>* image, double unit) {
  std::vector<float> near;
  double deep = 0;
  splitBand<D>(image, 4 * unit, near, deep);
  return shiftedVolume(near, deep, 0.0, unit, voxelVolumeOf<D>(image));
}

template <unsigned D>
bool shiftToVolume(FloatImage<D>* image, double target, double unit) {
  std::vector<float> near;
  double deep = 0;
  splitBand<D>(image, 4 * unit, near, deep);
  const double voxel = voxelVolumeOf<D>(image);
  double lo = -3 * unit, hi = 3 * unit;  // the volume decreases as the shift grows
  if (shiftedVolume(near, deep, lo, unit, voxel) < target || shiftedVolume(near, deep, hi, unit, voxel) > target)
    return false;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (shiftedVolume(near, deep, mid, unit, voxel) > target ? lo : hi) = mid;
  }
  addConstant<D>(image, float(0.5 * (lo + hi)));
  return true;
}

template <unsigned D>
void addConstant(FloatImage<D>* image, float c) {
  itk::ImageRegionIterator<FloatImage<D>> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) it.Set(it.Get() + c);
}

template <unsigned D>
double interpolateAt(const FloatImage<D>* image, const double* p, bool* inside) {
  using Interp = itk::LinearInterpolateImageFunction<FloatImage<D>, double>;
  auto interp = Interp::New();
  interp->SetInputImage(image);
  typename FloatImage<D>::PointType pt;
  for (unsigned d = 0; d < D; ++d) pt[d] = p[d];
  const bool in = interp->IsInsideBuffer(pt);
  if (inside) *inside = in;
  if (!in) return std::numeric_limits<double>::quiet_NaN();
  return interp->Evaluate(pt);
}

#define PSSM_INSTANTIATE_LEVELSET(D)                                                              \
  template FloatImage<D>::Pointer antialias<D>(const FloatImage<D>*, int, double);                \
  template FloatImage<D>::Pointer binaryToLevelSet<D>(const FloatImage<D>*);                      \
  template FloatImage<D>::Pointer signedDistance<D>(const FloatImage<D>*, double);                \
  template FloatImage<D>::Pointer gaussianBlur<D>(const FloatImage<D>*, double);                  \
  template double interiorVolume<D>(const FloatImage<D>*);                                        \
  template void addConstant<D>(FloatImage<D>*, float);                                            \
  template double levelSetVolume<D>(const FloatImage<D>*, double);                                \
  template bool shiftToVolume<D>(FloatImage<D>*, double, double);                                            \
  template double interpolateAt<D>(const FloatImage<D>*, const double*, bool*);
PSSM_INSTANTIATE_LEVELSET(2)
PSSM_INSTANTIATE_LEVELSET(3)

}  // namespace pssm
