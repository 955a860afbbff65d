#include "pssm/Image/FeatureSize.h"

#include <itkImageRegionConstIteratorWithIndex.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pssm {

template <unsigned D>
FeatureSizeEstimate estimateFeatureSize(const FloatImage<D>* distance, double gradientThreshold,
                                        double minDistanceVoxels) {
  const auto region = distance->GetLargestPossibleRegion();
  const auto sp = distance->GetSpacing();
  double h = sp[0];
  for (unsigned d = 1; d < D; ++d) h = std::min(h, double(sp[d]));
  FeatureSizeEstimate est;
  est.localFeatureSize = std::numeric_limits<double>::infinity();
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
    if (std::sqrt(g2) < gradientThreshold) {
      ++est.medialVoxels;
      if (std::abs(v) < est.localFeatureSize) {
        est.localFeatureSize = std::abs(v);
        est.insideMin = v < 0;
      }
    }
  }
  return est;
}

template FeatureSizeEstimate estimateFeatureSize<2>(const FloatImage<2>*, double, double);
template FeatureSizeEstimate estimateFeatureSize<3>(const FloatImage<3>*, double, double);

}  // namespace pssm
