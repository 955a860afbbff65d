#include "pssm/Alignment/Procrustes.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

void checkShapes(const std::vector<PointMatrix>& shapes, const ProcrustesOptions& options) {
  if (shapes.empty()) throw InvalidArgument("generalizedProcrustes: no shapes");
  const auto n = shapes.front().rows();
  const auto d = shapes.front().cols();
  if (d < 1) throw InvalidArgument("generalizedProcrustes: points have no coordinates");
  if (n < options.minimumPoints)
    throw InvalidArgument("generalizedProcrustes: " + std::to_string(n) +
                          " points per shape, at least " + std::to_string(options.minimumPoints) +
                          " needed");
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (shapes[i].rows() != n || shapes[i].cols() != d)
      throw InvalidArgument("generalizedProcrustes: shape " + std::to_string(i) + " is " +
                            std::to_string(shapes[i].rows()) + "x" +
                            std::to_string(shapes[i].cols()) + ", shape 0 is " +
                            std::to_string(n) + "x" + std::to_string(d));
    if (!shapes[i].allFinite())
      throw InvalidArgument("generalizedProcrustes: shape " + std::to_string(i) +
                            " has a non-finite coordinate");
  }
}

/// Rotation R (det +1) minimizing sum_k |R x_k - m_k|^2 for centred rows x (of X) and m (of M).
Matrix bestRotation(const PointMatrix& X, const PointMatrix& M) {
  const Matrix C = M.transpose() * X;  // sum_k m_k x_k^T
  Eigen::JacobiSVD<Matrix> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Matrix U = svd.matrixU();
  const Matrix V = svd.matrixV();
  Vector signs = Vector::Ones(C.rows());
  if ((U * V.transpose()).determinant() < 0) signs(C.rows() - 1) = -1;  // reflection guard
  return U * signs.asDiagonal() * V.transpose();
}

}  // namespace

ProcrustesResult generalizedProcrustes(const std::vector<PointMatrix>& shapes,
                                       const ProcrustesOptions& options) {
  checkShapes(shapes, options);
  const std::size_t N = shapes.size();
  const int n = int(shapes.front().rows());
  const int d = int(shapes.front().cols());

  std::vector<Vector> centroid(N, Vector::Zero(d));
  std::vector<PointMatrix> centred(N);
  std::vector<double> sizeSq(N);
  for (std::size_t i = 0; i < N; ++i) {
    if (options.translation) centroid[i] = shapes[i].colwise().mean().transpose();
    centred[i] = shapes[i];
    centred[i].rowwise() -= centroid[i].transpose();
    sizeSq[i] = centred[i].squaredNorm();
  }

  std::vector<Matrix> R(N, Matrix::Identity(d, d));
  std::vector<double> s(N, 1.0);
  std::vector<PointMatrix> aligned = centred;
  auto meanOf = [&]() {
    PointMatrix m = PointMatrix::Zero(n, d);
    for (const auto& a : aligned) m += a;
    return PointMatrix(m / double(N));
  };
  auto sumOfSquares = [&](const PointMatrix& m) {
    double ss = 0;
    for (const auto& a : aligned) ss += (a - m).squaredNorm();
    return ss;
  };

  ProcrustesResult result;
  PointMatrix mean = meanOf();
  double ss = sumOfSquares(mean);
  const bool estimate = options.rotation || options.scaling;
  for (int it = 0; estimate && it < options.maxIterations; ++it) {
    for (std::size_t i = 0; i < N; ++i) {
      if (sizeSq[i] == 0) continue;  // degenerate shape: identity rotation, scale 1
      if (options.rotation) R[i] = bestRotation(centred[i], mean);
      if (options.scaling) {
        const double proj = (mean.array() * (centred[i] * R[i].transpose()).array()).sum();
        s[i] = proj > 0 ? proj / sizeSq[i] : 1.0;
      }
    }
    if (options.scaling) {
      double logSum = 0;
      int count = 0;
      for (std::size_t i = 0; i < N; ++i)
        if (sizeSq[i] > 0) logSum += std::log(s[i]), ++count;
      const double g = count ? std::exp(logSum / count) : 1.0;
      for (std::size_t i = 0; i < N; ++i)
        if (sizeSq[i] > 0) s[i] /= g;
    }
    for (std::size_t i = 0; i < N; ++i) aligned[i] = s[i] * (centred[i] * R[i].transpose());
    mean = meanOf();
    const double next = sumOfSquares(mean);
    result.iterations = it + 1;
    const double change = std::abs(ss - next);
    ss = next;
    // Rounding floor: an exact fit leaves ss ~ 1e-30 * size, whose changes are pure noise.
    double size = 0;
    for (const auto& a : aligned) size += a.squaredNorm();
    if (change <= options.tolerance * ss + 1e-15 * size) {
      result.converged = true;
      break;
    }
  }
  if (!estimate) result.converged = true;

  result.transforms.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    SimilarityTransform& t = result.transforms[i];
    t.scale = s[i];
    t.rotation = R[i];
    t.translation = -(s[i] * (R[i] * centroid[i]));
  }
  result.mean = mean;
  result.sumOfSquares = ss;
  return result;
}

}  // namespace pssm
