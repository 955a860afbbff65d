#pragma once
// Operations on binary segmentations (float images holding 0 = background, 1 = foreground).
// All keep spacing, origin and direction. Instantiated for D = 2 and 3.
#include <vector>

#include "pssm/IO/ImageIO.h"

namespace pssm {

/// Distinct voxel values of `image` in increasing order; stops after `maxCount` + 1 values.
template <unsigned D>
std::vector<float> distinctValues(const FloatImage<D>* image, std::size_t maxCount = 16);

/// Foreground where the voxel equals `label` exactly: output 1, elsewhere 0.
template <unsigned D>
typename FloatImage<D>::Pointer selectLabel(const FloatImage<D>* image, float label);

/// Foreground where the voxel is strictly greater than `threshold`.
template <unsigned D>
typename FloatImage<D>::Pointer thresholdAbove(const FloatImage<D>* image, float threshold);

/// Number of foreground (non-zero) voxels.
template <unsigned D>
std::size_t countForeground(const FloatImage<D>* binary);

/// Largest connected component of the foreground, fully connected (26-neighbourhood in 3D).
/// `componentCount` receives how many components the input had.
template <unsigned D>
typename FloatImage<D>::Pointer largestComponent(const FloatImage<D>* binary, std::size_t* componentCount = nullptr);

/// Fill interior holes: background not connected (face connectivity) to the image border
/// becomes foreground. `filled` receives the number of voxels changed.
template <unsigned D>
typename FloatImage<D>::Pointer fillHoles(const FloatImage<D>* binary, std::size_t* filled = nullptr);

/// Number of connected components of the voxels with value < `level` (face connectivity);
/// used to count pieces of a level set's interior.
template <unsigned D>
std::size_t countComponentsBelow(const FloatImage<D>* image, float level);

}  // namespace pssm
