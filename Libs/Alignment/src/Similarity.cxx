#include "pssm/Alignment/Similarity.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

SimilarityTransform SimilarityTransform::identity(int dim) {
  SimilarityTransform t;
  t.rotation = Matrix::Identity(dim, dim);
  t.translation = Vector::Zero(dim);
  return t;
}

Matrix SimilarityTransform::homogeneous() const {
  const int d = dim();
  Matrix M = Matrix::Identity(d + 1, d + 1);
  M.topLeftCorner(d, d) = scale * rotation;
  M.topRightCorner(d, 1) = translation;
  return M;
}

SimilarityTransform SimilarityTransform::fromHomogeneous(const Matrix& M) {
  const int d = int(M.rows()) - 1;
  if (d < 1 || M.cols() != M.rows())
    throw InvalidArgument("similarity transform: matrix must be (D+1)x(D+1), got " +
                          std::to_string(M.rows()) + "x" + std::to_string(M.cols()));
  const double tol = 1e-8;
  for (int j = 0; j < d; ++j)
    if (std::abs(M(d, j)) > tol)
      throw InvalidArgument("similarity transform: last row must be [0 ... 0 1]");
  if (std::abs(M(d, d) - 1) > tol)
    throw InvalidArgument("similarity transform: last row must be [0 ... 0 1]");
  const Matrix A = M.topLeftCorner(d, d);
  const double det = A.determinant();
  if (!(det > 0))
    throw InvalidArgument("similarity transform: linear part has determinant <= 0 (reflection)");
  const double s = std::pow(det, 1.0 / d);
  const Matrix R = A / s;
  if ((R.transpose() * R - Matrix::Identity(d, d)).norm() > 1e-8 * d)
    throw InvalidArgument("similarity transform: linear part is not a scaled rotation");
  SimilarityTransform t;
  t.scale = s;
  t.rotation = R;
  t.translation = M.topRightCorner(d, 1);
  return t;
}

PointMatrix SimilarityTransform::apply(const PointMatrix& points) const {
  if (points.cols() != dim())
    throw InvalidArgument("similarity transform: points have " + std::to_string(points.cols()) +
                          " columns, transform dimension is " + std::to_string(dim()));
  PointMatrix out = scale * (points * rotation.transpose());
  out.rowwise() += translation.transpose();
  return out;
}

SimilarityTransform SimilarityTransform::inverse() const {
  SimilarityTransform t;
  t.scale = 1.0 / scale;
  t.rotation = rotation.transpose();
  t.translation = -(t.scale * (t.rotation * translation));
  return t;
}

SimilarityTransform SimilarityTransform::operator*(const SimilarityTransform& o) const {
  SimilarityTransform t;
  t.scale = scale * o.scale;
  t.rotation = rotation * o.rotation;
  t.translation = scale * (rotation * o.translation) + translation;
  return t;
}

SimilarityTransform alignPoints(const PointMatrix& source, const PointMatrix& target, bool scaling) {
  if (source.rows() != target.rows() || source.cols() != target.cols() || source.rows() < 1)
    throw InvalidArgument("alignPoints: source is " + std::to_string(source.rows()) + "x" +
                          std::to_string(source.cols()) + ", target is " +
                          std::to_string(target.rows()) + "x" + std::to_string(target.cols()));
  // Eigen::umeyama takes points as columns and guards against reflections (det R = +1).
  const Matrix src = source.transpose();
  const Matrix dst = target.transpose();
  const int d = int(source.cols());
  const Vector srcMean = src.rowwise().mean();
  if ((src.colwise() - srcMean).squaredNorm() == 0) {
    // All source points coincide: only the translation is determined.
    SimilarityTransform t = SimilarityTransform::identity(d);
    t.translation = dst.rowwise().mean() - srcMean;
    return t;
  }
  Matrix M = Eigen::umeyama(src, dst, scaling);
  SimilarityTransform t;
  const Matrix A = M.topLeftCorner(d, d);
  // umeyama returns c*R; recover c as the column norm (R orthonormal).
  t.scale = scaling ? A.col(0).norm() : 1.0;
  t.rotation = A / t.scale;
  t.translation = M.topRightCorner(d, 1);
  return t;
}

}  // namespace pssm
