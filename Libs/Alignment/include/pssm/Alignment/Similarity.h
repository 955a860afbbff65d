#pragma once
// Similarity transforms x -> s R x + t in any dimension, and their homogeneous matrices
// ((D+1) x (D+1): 4x4 in 3D, 3x3 in 2D; the last row is [0 ... 0 1]).
#include "pssm/Common/Types.h"

namespace pssm {

/// x -> scale * rotation * x + translation. rotation is D x D orthonormal with det = +1
/// (generalizedProcrustes never returns a reflection).
struct SimilarityTransform {
  double scale = 1.0;
  Matrix rotation;     ///< D x D
  Vector translation;  ///< D

  static SimilarityTransform identity(int dim);
  int dim() const { return int(translation.size()); }

  /// (D+1) x (D+1) homogeneous matrix [sR t; 0 1].
  Matrix homogeneous() const;
  /// Inverse of homogeneous(). Throws InvalidArgument when M is not (D+1)x(D+1) with last row
  /// [0..0 1] or its linear part is not a positive multiple of a rotation (tolerance 1e-8 relative).
  static SimilarityTransform fromHomogeneous(const Matrix& M);

  /// Apply to the rows of an n x D point matrix.
  PointMatrix apply(const PointMatrix& points) const;
  Vector apply(const Vector& x) const { return scale * (rotation * x) + translation; }
  SimilarityTransform inverse() const;
  /// (this * other)(x) = this(other(x)).
  SimilarityTransform operator*(const SimilarityTransform& other) const;
};

/// Best similarity (or rigid when scaling = false) mapping the rows of `source` onto the rows of
/// `target` in the least-squares sense (Umeyama's method, Eigen::umeyama), det(R) = +1 always.
/// source, target: n x D with the same n >= 1. InvalidArgument on shape mismatch.
SimilarityTransform alignPoints(const PointMatrix& source, const PointMatrix& target, bool scaling);

}  // namespace pssm
