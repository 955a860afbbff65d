#pragma once
// Thin-plate-spline warps in 3D and the transfer of per-particle values onto mesh vertices.
// Plain Eigen; used by surface reconstruction (Reconstruction.h) and the report.
#include <Eigen/Core>
#include <Eigen/LU>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Common/Types.h"

namespace pssm {

/// Regularised 3D thin-plate spline f(x) = a0 + A x + sum_i w_i |x - c_i| (kernel phi(r) = r,
/// the biharmonic Green's function in 3D) through M control points c_i (rows of `source`).
/// The (M+4)x(M+4) system [K + lambda I, P; P^T, 0] [w; a] = [y; 0] is factorised once in the
/// constructor, so many targets sharing the same source (mean, mode samples, group means) cost
/// one back-substitution each. lambda = 0 interpolates exactly; lambda > 0 (same unit as the
/// coordinates) trades exactness for smoothness. An affine target map is reproduced exactly
/// for any lambda (its w is zero).
class ThinPlateSpline3 {
public:
  /// source: M x 3 control points, M >= 4 and not all coplanar. Throws InvalidArgument for too
  /// few/non-finite points or negative lambda, NumericalError when the system is singular
  /// (duplicate or coplanar control points with lambda = 0).
  ThinPlateSpline3(const PointMatrix& source, double lambda);

  /// Coefficients of the warp taking the control points to `target` (M x 3): (M+4) x 3.
  Eigen::MatrixXd solve(const PointMatrix& target) const;
  /// Evaluate a warp with coefficients from solve() at the rows of `points` (n x 3).
  PointMatrix apply(const Eigen::MatrixXd& coefficients, const PointMatrix& points) const;
  /// Jacobian (3 x 3, d f_r / d x_c) of a warp with coefficients from solve() at `point`; a
  /// non-positive determinant means the warp folds space there.
  Eigen::Matrix3d jacobian(const Eigen::MatrixXd& coefficients, const Eigen::Vector3d& point) const;
  /// solve + apply.
  PointMatrix warp(const PointMatrix& target, const PointMatrix& points) const {
    return apply(solve(target), points);
  }
  int numControlPoints() const { return static_cast<int>(source_.rows()); }

private:
  PointMatrix source_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

/// Per-vertex unit normals (area-weighted face normals; counter-clockwise faces point outward).
/// Vertices with no faces get a zero normal.
PointMatrix vertexNormals(const TriangleMesh& mesh);

/// Interpolates per-particle values (M x k) at arbitrary points (n x 3) with normalised Gaussian
/// weights exp(-d^2 / (2 sigma^2)) over the particles within 3 sigma; sigma defaults (<= 0) to the
/// median nearest-neighbour distance of the particles. A point with no particle within 3 sigma
/// takes its nearest particle's value.
Eigen::MatrixXd interpolateParticleValues(const PointMatrix& particles, const Eigen::MatrixXd& values,
                                          const PointMatrix& points, double sigma = 0.0);

/// Median distance from each particle to its nearest other particle (0 for fewer than 2).
double medianNearestNeighbourDistance(const PointMatrix& particles);

}  // namespace pssm
