#include "pssm/Image/Binary.h"

#include <itkBinaryThresholdImageFilter.h>
#include <itkConnectedComponentImageFilter.h>
#include <itkImageRegionConstIterator.h>
#include <itkImageRegionIterator.h>
#include <itkImageRegionIteratorWithIndex.h>
#include <itkRelabelComponentImageFilter.h>

#include <set>

namespace pssm {

template <unsigned D>
using LabelImage = itk::Image<unsigned int, D>;

template <unsigned D>
static typename FloatImage<D>::Pointer sameGrid(const FloatImage<D>* image) {
  auto out = FloatImage<D>::New();
  out->CopyInformation(image);
  out->SetRegions(image->GetLargestPossibleRegion());
  out->Allocate();
  return out;
}

template <unsigned D, class Pred>
static typename FloatImage<D>::Pointer mapToBinary(const FloatImage<D>* image, Pred pred) {
  auto out = sameGrid<D>(image);
  itk::ImageRegionConstIterator<FloatImage<D>> in(image, image->GetLargestPossibleRegion());
  itk::ImageRegionIterator<FloatImage<D>> o(out, out->GetLargestPossibleRegion());
  for (; !in.IsAtEnd(); ++in, ++o) o.Set(pred(in.Get()) ? 1.0f : 0.0f);
  return out;
}

template <unsigned D>
std::vector<float> distinctValues(const FloatImage<D>* image, std::size_t maxCount) {
  std::set<float> values;
  itk::ImageRegionConstIterator<FloatImage<D>> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) {
    values.insert(it.Get());
    if (values.size() > maxCount) break;
  }
  return {values.begin(), values.end()};
}

template <unsigned D>
typename FloatImage<D>::Pointer selectLabel(const FloatImage<D>* image, float label) {
  return mapToBinary<D>(image, [label](float v) { return v == label; });
}

template <unsigned D>
typename FloatImage<D>::Pointer thresholdAbove(const FloatImage<D>* image, float threshold) {
  return mapToBinary<D>(image, [threshold](float v) { return v > threshold; });
}

template <unsigned D>
std::size_t countForeground(const FloatImage<D>* binary) {
  std::size_t n = 0;
  itk::ImageRegionConstIterator<FloatImage<D>> it(binary, binary->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) n += it.Get() != 0.0f;
  return n;
}

template <unsigned D>
static typename LabelImage<D>::Pointer labelComponents(const FloatImage<D>* mask01, bool fullyConnected,
                                                       std::size_t* count) {
  using Thr = itk::BinaryThresholdImageFilter<FloatImage<D>, LabelImage<D>>;
  auto thr = Thr::New();
  thr->SetInput(mask01);
  thr->SetLowerThreshold(0.5f);
  thr->SetInsideValue(1);
  thr->SetOutsideValue(0);
  using CC = itk::ConnectedComponentImageFilter<LabelImage<D>, LabelImage<D>>;
  auto cc = CC::New();
  cc->SetInput(thr->GetOutput());
  cc->SetFullyConnected(fullyConnected);
  using Relabel = itk::RelabelComponentImageFilter<LabelImage<D>, LabelImage<D>>;
  auto relabel = Relabel::New();  // label 1 = largest component (ties: lower original label first)
  relabel->SetInput(cc->GetOutput());
  relabel->Update();
  if (count) *count = relabel->GetNumberOfObjects();
  typename LabelImage<D>::Pointer out = relabel->GetOutput();
  out->DisconnectPipeline();
  return out;
}

template <unsigned D>
typename FloatImage<D>::Pointer largestComponent(const FloatImage<D>* binary, std::size_t* componentCount) {
  auto labels = labelComponents<D>(binary, true, componentCount);
  auto out = sameGrid<D>(binary);
  itk::ImageRegionConstIterator<LabelImage<D>> l(labels, labels->GetLargestPossibleRegion());
  itk::ImageRegionIterator<FloatImage<D>> o(out, out->GetLargestPossibleRegion());
  for (; !l.IsAtEnd(); ++l, ++o) o.Set(l.Get() == 1 ? 1.0f : 0.0f);
  return out;
}

template <unsigned D>
typename FloatImage<D>::Pointer fillHoles(const FloatImage<D>* binary, std::size_t* filled) {
  // Background components (face connected) that touch the border are the outside; every other
  // background voxel is a hole. Labelling all background components handles several seeds at once.
  auto background = mapToBinary<D>(binary, [](float v) { return v == 0.0f; });
  auto labels = labelComponents<D>(background.GetPointer(), false, nullptr);
  const auto region = labels->GetLargestPossibleRegion();
  std::set<unsigned> outside;
  itk::ImageRegionConstIteratorWithIndex<LabelImage<D>> it(labels, region);
  for (; !it.IsAtEnd(); ++it) {
    if (it.Get() == 0) continue;
    const auto idx = it.GetIndex();
    for (unsigned d = 0; d < D; ++d)
      if (idx[d] == region.GetIndex(d) || idx[d] == region.GetIndex(d) + long(region.GetSize(d)) - 1) {
        outside.insert(it.Get());
        break;
      }
  }
  auto out = sameGrid<D>(binary);
  std::size_t changed = 0;
  itk::ImageRegionConstIterator<LabelImage<D>> l(labels, region);
  itk::ImageRegionConstIterator<FloatImage<D>> b(binary, region);
  itk::ImageRegionIterator<FloatImage<D>> o(out, region);
  for (; !l.IsAtEnd(); ++l, ++b, ++o) {
    const bool hole = l.Get() != 0 && !outside.count(l.Get());
    changed += hole;
    o.Set(hole ? 1.0f : (b.Get() != 0.0f ? 1.0f : 0.0f));
  }
  if (filled) *filled = changed;
  return out;
}

template <unsigned D>
std::size_t countComponentsBelow(const FloatImage<D>* image, float level) {
  auto mask = mapToBinary<D>(image, [level](float v) { return v < level; });
  std::size_t n = 0;
  labelComponents<D>(mask.GetPointer(), false, &n);
  return n;
}

#define PSSM_INSTANTIATE_BINARY(D)                                                                           \
  template std::vector<float> distinctValues<D>(const FloatImage<D>*, std::size_t);                          \
  template FloatImage<D>::Pointer selectLabel<D>(const FloatImage<D>*, float);                               \
  template FloatImage<D>::Pointer thresholdAbove<D>(const FloatImage<D>*, float);                            \
  template std::size_t countForeground<D>(const FloatImage<D>*);                                             \
  template FloatImage<D>::Pointer largestComponent<D>(const FloatImage<D>*, std::size_t*);                   \
  template FloatImage<D>::Pointer fillHoles<D>(const FloatImage<D>*, std::size_t*);                          \
  template std::size_t countComponentsBelow<D>(const FloatImage<D>*, float);
PSSM_INSTANTIATE_BINARY(2)
PSSM_INSTANTIATE_BINARY(3)

}  // namespace pssm
