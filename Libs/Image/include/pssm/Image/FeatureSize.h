#pragma once
// Local feature size of a shape from its signed distance transform, used to choose a blur sigma
// that cannot open holes (docs/algorithms/grooming.md, "blur auto").
#include <cstddef>

#include "pssm/IO/ImageIO.h"

namespace pssm {

struct FeatureSizeEstimate {
  /// Smallest |distance| (physical units) found on the medial axis inside or outside the shape:
  /// half the thinnest wall or the narrowest gap, bounded by the smallest radius of curvature.
  /// +infinity when no medial voxel was found (e.g. a half space).
  double localFeatureSize = 0;
  bool insideMin = true;         ///< the minimum lies inside the shape (a thin wall), else outside (a gap)
  std::size_t medialVoxels = 0;  ///< number of voxels classified as medial
};

/// Medial (ridge) voxels are those whose central-difference gradient magnitude of `distance` is
/// below `gradientThreshold` (a distance function has |grad| = 1 except on its medial axis; across a
/// wall or gap whose two sides face each other it drops towards 0, at a convex edge of dihedral angle
/// a it is sin(a/2), so 0.5 ignores edges sharper than 60 degrees), ignoring the voxels within
/// `minDistanceVoxels` voxels of the surface and the one-voxel image border. The feature size is the
/// `rank`-th smallest |distance| over the medial voxels, so that a few voxels of noise do not decide it
/// while any wall or gap covering `rank` medial voxels does.
template <unsigned D>
FeatureSizeEstimate estimateFeatureSize(const FloatImage<D>* distance, double gradientThreshold = 0.5,
                                        double minDistanceVoxels = 0.5, std::size_t rank = 8);

}  // namespace pssm
