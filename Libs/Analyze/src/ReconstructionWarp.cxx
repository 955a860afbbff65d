#include "pssm/Analyze/ReconstructionWarp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pssm/Common/Exceptions.h"

namespace pssm {

ThinPlateSpline3::ThinPlateSpline3(const PointMatrix& source, double lambda) : source_(source) {
  const Eigen::Index m = source.rows();
  if (source.cols() != 3) throw InvalidArgument("thin-plate spline: control points must have 3 columns");
  if (m < 4) throw InvalidArgument("thin-plate spline: needs at least 4 control points, got " + std::to_string(m));
  if (!source.allFinite()) throw InvalidArgument("thin-plate spline: non-finite control point");
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    throw InvalidArgument("thin-plate spline: regularisation must be finite and >= 0");
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m + 4, m + 4);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) {
      const double r = (source.row(i) - source.row(j)).norm();
      a(i, j) = r;
      a(j, i) = r;
    }
    a(i, i) = lambda;
    a(i, m) = 1.0;
    a(m, i) = 1.0;
    for (int d = 0; d < 3; ++d) {
      a(i, m + 1 + d) = source(i, d);
      a(m + 1 + d, i) = source(i, d);
    }
  }
  lu_.compute(a);
  // PartialPivLU does not report singularity; check the pivots relative to the matrix scale.
  const Eigen::VectorXd piv = lu_.matrixLU().diagonal().cwiseAbs();
  const double scale = std::max(1.0, a.cwiseAbs().maxCoeff());
  if (!piv.allFinite() || piv.minCoeff() <= 1e-12 * scale)
    throw NumericalError("thin-plate spline: singular system (duplicate or coplanar control points?)");
}

Eigen::MatrixXd ThinPlateSpline3::solve(const PointMatrix& target) const {
  const Eigen::Index m = source_.rows();
  if (target.rows() != m || target.cols() != 3)
    throw InvalidArgument("thin-plate spline: target has " + std::to_string(target.rows()) + " points, source " +
                          std::to_string(m));
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m + 4, 3);
  rhs.topRows(m) = target;
  Eigen::MatrixXd c = lu_.solve(rhs);
  if (!c.allFinite()) throw NumericalError("thin-plate spline: non-finite coefficients");
  return c;
}

PointMatrix ThinPlateSpline3::apply(const Eigen::MatrixXd& c, const PointMatrix& points) const {
  const Eigen::Index m = source_.rows();
  if (c.rows() != m + 4 || c.cols() != 3) throw InvalidArgument("thin-plate spline: coefficients have wrong shape");
  PointMatrix out(points.rows(), 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    const Eigen::RowVector3d x = points.row(p);
    Eigen::RowVector3d y = c.row(m) + x(0) * c.row(m + 1) + x(1) * c.row(m + 2) + x(2) * c.row(m + 3);
    for (Eigen::Index i = 0; i < m; ++i) y += (x - source_.row(i)).norm() * c.row(i);
    out.row(p) = y;
  }
  return out;
}

Eigen::Matrix3d ThinPlateSpline3::jacobian(const Eigen::MatrixXd& c, const Eigen::Vector3d& x) const {
  const Eigen::Index m = source_.rows();
  if (c.rows() != m + 4 || c.cols() != 3) throw InvalidArgument("thin-plate spline: coefficients have wrong shape");
  Eigen::Matrix3d j = c.block(m + 1, 0, 3, 3).transpose();  // affine part: row r = output coordinate
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Vector3d d = x - source_.row(i).transpose();
    const double r = d.norm();
    if (r > 0) j += c.row(i).transpose() * (d / r).transpose();  // grad |x - c_i| = (x - c_i)/r
  }
  return j;
}

PointMatrix vertexNormals(const TriangleMesh& mesh) {
  PointMatrix n = PointMatrix::Zero(mesh.numVertices(), 3);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose();
    const Eigen::Vector3d b = mesh.V.row(mesh.F(f, 1)).transpose();
    const Eigen::Vector3d c = mesh.V.row(mesh.F(f, 2)).transpose();
    const Eigen::RowVector3d fn = (b - a).cross(c - a).transpose();  // |fn| = 2 * area
    for (int k = 0; k < 3; ++k) n.row(mesh.F(f, k)) += fn;
  }
  for (int i = 0; i < n.rows(); ++i) {
    const double len = n.row(i).norm();
    if (len > 0) n.row(i) /= len;
  }
  return n;
}

double medianNearestNeighbourDistance(const PointMatrix& particles) {
  const Eigen::Index m = particles.rows();
  if (m < 2) return 0.0;
  std::vector<double> nn(m, std::numeric_limits<double>::infinity());
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j)
      if (j != i) nn[i] = std::min(nn[i], (particles.row(i) - particles.row(j)).squaredNorm());
  std::nth_element(nn.begin(), nn.begin() + m / 2, nn.end());
  return std::sqrt(nn[m / 2]);
}

Eigen::MatrixXd interpolateParticleValues(const PointMatrix& particles, const Eigen::MatrixXd& values,
                                          const PointMatrix& points, double sigma) {
  if (values.rows() != particles.rows())
    throw InvalidArgument("interpolateParticleValues: " + std::to_string(values.rows()) + " values for " +
                          std::to_string(particles.rows()) + " particles");
  if (particles.rows() == 0) throw InvalidArgument("interpolateParticleValues: no particles");
  if (sigma <= 0) sigma = medianNearestNeighbourDistance(particles);
  if (sigma <= 0) sigma = 1.0;  // a single particle (or all coincident): every point takes its value
  const double cutoff2 = 9.0 * sigma * sigma;
  const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
  Eigen::MatrixXd out(points.rows(), values.cols());
#pragma omp parallel for schedule(static)
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    Eigen::RowVectorXd acc = Eigen::RowVectorXd::Zero(values.cols());
    double wsum = 0.0, best = std::numeric_limits<double>::infinity();
    Eigen::Index nearest = 0;
    for (Eigen::Index i = 0; i < particles.rows(); ++i) {
      const double d2 = (points.row(p) - particles.row(i)).squaredNorm();
      if (d2 < best) {
        best = d2;
        nearest = i;
      }
      if (d2 <= cutoff2) {
        const double w = std::exp(-d2 * inv2s2);
        acc += w * values.row(i);
        wsum += w;
      }
    }
    out.row(p) = wsum > 0 ? Eigen::RowVectorXd(acc / wsum) : Eigen::RowVectorXd(values.row(nearest));
  }
  return out;
}

}  // namespace pssm
