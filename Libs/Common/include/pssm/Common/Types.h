#pragma once
// Eigen aliases used across ParticleSSM. Shape-space data is one column per shape.
#include <Eigen/Core>

namespace pssm {
using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Matrix4 = Eigen::Matrix4d;
template <unsigned D>
using Point = Eigen::Matrix<double, int(D), 1>;
/// Points as rows: n x D.
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace pssm
