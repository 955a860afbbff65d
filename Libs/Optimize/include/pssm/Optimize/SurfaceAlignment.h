#pragma once
// Pose of every shape before any particle exists (issue 9: correspondences must not depend on
// how the shapes sit). Generalized Procrustes needs corresponding particles (at least 10), so
// the first split rounds would otherwise compare shapes in their image frames: a rotated shape
// gets its first particle and its split directions on another part of the anatomy, and those
// choices are never undone. From surface samples (SurfaceDomain::surfaceSamples) every shape is
// aligned to shape 0 by ICP: the scale is fixed at the start (the ratio of the centroid sizes with
// scaling, else 1: a free scale lets nearest-point ICP shrink a turned shape onto part of shape 0),
// and each iteration fits the rotation and translation to the closest 80% of the nearest-sample
// pairs (parts that differ between shapes, a longer finger, do not pull the fit). Starts: the
// identity about the centroids, every proper principal-axes match also turned by +-15 degrees
// in each coordinate plane, and in 2D every 30 degrees. The start
// with the lowest symmetric RMS distance wins, except that an input pose that is already aligned
// (ICP from the identity turns it by < 20 degrees and fits within 2x the best RMS) is kept:
// near-symmetric shapes can fit slightly better with exchanged axes.
// docs/algorithms/optimizer.md, "Initial alignment".
#include <vector>

#include "pssm/Particles/Geometry.h"

namespace pssm {

template <unsigned D>
struct SurfaceAlignmentResult {
  std::vector<TransformD<D>> toReference;  ///< per shape: its frame -> shape 0's (shape 0: identity)
  std::vector<double> rms;                 ///< symmetric RMS sample distance after alignment
  std::vector<int> iterations;             ///< ICP iterations of the winning start
  std::vector<bool> converged;             ///< relative RMS change fell below the tolerance
};

/// samples[s]: n_s x D surface points of shape s (n_s >= D + 1). scaling: the scale is the
/// centroid-size ratio (RMS distance of the samples from their centroid), else 1.
template <unsigned D>
SurfaceAlignmentResult<D> alignSurfaces(const std::vector<PositionsD<D>>& samples, bool scaling,
                                        int maxIterations = 60, double tolerance = 1e-7);

}  // namespace pssm
