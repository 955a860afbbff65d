#pragma once
// Fixed-size point and matrix aliases of the particle system (D = 2 or 3).
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace pssm {

template <unsigned D>
using PointD = Eigen::Matrix<double, int(D), 1>;
template <unsigned D>
using MatrixD = Eigen::Matrix<double, int(D), int(D)>;
/// Homogeneous transform: 3x3 in 2D, 4x4 in 3D.
template <unsigned D>
using TransformD = Eigen::Matrix<double, int(D) + 1, int(D) + 1>;
/// n x D particle positions, one particle per row.
template <unsigned D>
using PositionsD = Eigen::Matrix<double, Eigen::Dynamic, int(D), Eigen::RowMajor>;

/// Apply a homogeneous transform to a point.
template <unsigned D>
inline PointD<D> applyTransform(const TransformD<D>& T, const PointD<D>& x) {
  return T.template topLeftCorner<int(D), int(D)>() * x + T.template topRightCorner<int(D), 1>();
}

/// Scale of a similarity's linear part A = s R: |det A|^(1/D).
template <unsigned D>
inline double similarityScale(const MatrixD<D>& A) {
  return std::pow(std::abs(A.determinant()), 1.0 / double(D));
}

/// Rotation of a similarity's linear part A = s R: A / s (identity when A is singular).
template <unsigned D>
inline MatrixD<D> similarityRotation(const MatrixD<D>& A) {
  const double s = similarityScale<D>(A);
  return s > 0 ? MatrixD<D>(A / s) : MatrixD<D>::Identity();
}

/// Rotation angle in degrees of a similarity's linear part (scale removed).
template <unsigned D>
inline double rotationDegrees(const MatrixD<D>& A) {
  const MatrixD<D> R = similarityRotation<D>(A);
  const double c = std::max(-1.0, std::min(1.0, D == 3 ? (R.trace() - 1.0) / 2.0 : R.trace() / 2.0));
  return std::acos(c) * 180.0 / 3.14159265358979323846;
}

}  // namespace pssm
