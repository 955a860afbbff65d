#pragma once
// Generalized Procrustes analysis (GPA) of N corresponding point sets, any dimension.
//
// Each shape i (n x D rows) gets a similarity T_i so that the aligned shapes T_i(X_i) are as close
// as possible to their common mean. Algorithm (docs/algorithms/procrustes.md):
//   1. centre every shape (translation = -centroid);
//   2. repeat: mean = average of the aligned shapes; align each centred shape to the mean
//      (rotation from the SVD of the D x D cross-covariance with a reflection guard, det R = +1;
//      scale s_i = <mean, R X_i> / |X_i|^2 when scaling); divide all scales by their geometric mean
//      (so the product of the scales is 1 and the model keeps the cohort's typical size);
//      until the relative decrease of sum_i |T_i(X_i) - mean|^2 is <= tolerance.
// The result is independent of the order of the shapes up to a common rotation of the mean;
// the first iteration's mean is the average of the centred shapes (no reference-shape bias).
#include <vector>

#include "pssm/Alignment/Similarity.h"

namespace pssm {

struct ProcrustesOptions {
  bool scaling = true;      ///< estimate per-shape scales (procrustes_scaling)
  bool rotation = true;     ///< estimate rotations (off: identity rotation)
  bool translation = true;  ///< remove centroids (off: zero translation)
  double tolerance = 1e-10; ///< relative decrease of the sum of squares that stops the loop
  int maxIterations = 100;
  int minimumPoints = 3;    ///< fewer points per shape -> InvalidArgument
};

struct ProcrustesResult {
  std::vector<SimilarityTransform> transforms;  ///< one per input shape, world = T_i(X_i)
  PointMatrix mean;                             ///< n x D mean of the aligned shapes
  double sumOfSquares = 0;                      ///< sum_i |T_i(X_i) - mean|_F^2 at the end
  int iterations = 0;
  bool converged = false;
};

/// shapes: N >= 1 matrices, each n x D with the same n and D (D >= 1). Throws InvalidArgument on
/// mismatched sizes, non-finite coordinates or n < options.minimumPoints. A degenerate shape
/// (all points equal) keeps scale 1 and identity rotation.
ProcrustesResult generalizedProcrustes(const std::vector<PointMatrix>& shapes,
                                       const ProcrustesOptions& options = {});

}  // namespace pssm
