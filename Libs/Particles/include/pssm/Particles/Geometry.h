#pragma once
// Fixed-size point and matrix aliases of the particle system (D = 2 or 3).
#include <Eigen/Core>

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

}  // namespace pssm
