#include "pssm/Image/FeatureSize.h"

#include <itkImageRegionConstIteratorWithIndex.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pssm {

template <unsigned D>
FeatureSizeEstimate estimateFeatureSize(const FloatImage<D>* distance, double gradientThreshold,
                                        double minDistanceVoxels, std::size_t rank) {
  const auto region = distance->GetLargestPossibleRegion();
  const auto sp = distance->GetSpacing();
  double h = sp[0];
  for (unsigned d = 1; d < D; ++d) h = std::min(h, double(sp[d]));
  FeatureSizeEstimate est;
  est.localFeatureSize = std::numeric_limits<double>::infinity();
  std::vector<float> medial;  // signed distances of the medial voxels
  itk::ImageRegionConstIteratorWithIndex<FloatImage<D>> it(distance, region);
  for (; !it.IsAtEnd(); ++it) {
    const auto idx = it.GetIndex();
    bool border = false;
    for (unsigned d = 0; d < D && !border; ++d)
      border = idx[d] <= region.GetIndex(d) || idx[d] >= region.GetIndex(d) + long(region.GetSize(d)) - 1;
    if (border) continue;
    const double v = it.Get();
    if (std::abs(v) < minDistanceVoxels * h) continue;
    double g2 = 0;
    for (unsigned d = 0; d < D; ++d) {
      auto a = idx, b = idx;
      a[d] += 1;
      b[d] -= 1;
      const double g = (double(distance->GetPixel(a)) - double(distance->GetPixel(b))) / (2 * sp[d]);
      g2 += g * g;
    }
    if (std::sqrt(g2) < gradientThreshold) medial.push_back(float(v));
  }
  est.medialVoxels = medial.size();
  if (medial.empty()) return est;
  const std::size_t k = std::min(std::max<std::size_t>(rank, 1), medial.size()) - 1;
  std::nth_element(medial.begin(), medial.begin() + long(k), medial.end(),
                   [](float a, float b) { return std::abs(a) < std::abs(b) || (std::abs(a) == std::abs(b) && a < b); });
  est.localFeatureSize = std::abs(medial[k]);
  est.insideMin = medial[k] < 0;
  return est;
}

template FeatureSizeEstimate estimateFeatureSize<2>(const FloatImage<2>*, double, double, std::size_t);
template FeatureSizeEstimate estimateFeatureSize<3>(const FloatImage<3>*, double, double, std::size_t);

}  // namespace pssm
