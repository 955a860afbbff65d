#include "pssm/Image/LevelSet.h"

#include <itkAntiAliasBinaryImageFilter.h>
#include <itkImageRegionConstIterator.h>
#include <itkImageRegionIterator.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkReinitializeLevelSetImageFilter.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>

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
  using Filter = itk::ReinitializeLevelSetImageFilter<FloatImage<D>>;
  auto f = Filter::New();
  f->SetInput(levelSet);
  f->SetLevelSetValue(isovalue);
  f->NarrowBandingOff();
  try {
    f->Update();
  } catch (const itk::ExceptionObject& e) {
    throw NumericalError(std::string("distance transform failed: ") + e.GetDescription());
  }
  typename FloatImage<D>::Pointer out = f->GetOutput();
  out->DisconnectPipeline();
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
  template double interpolateAt<D>(const FloatImage<D>*, const double*, bool*);
PSSM_INSTANTIATE_LEVELSET(2)
PSSM_INSTANTIATE_LEVELSET(3)

}  // namespace pssm
