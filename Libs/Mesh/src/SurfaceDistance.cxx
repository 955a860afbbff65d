#include "pssm/Mesh/SurfaceDistance.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {

// A face in its own 2D frame: corner 0 at the origin, corner 1 on +x.
struct FaceFrame {
  Eigen::Vector2d q[3];
  Eigen::Matrix2d solveMatrix;  // rows 2 q_k^T, k = 1, 2
  bool wellConditioned = false;
};

FaceFrame frameOf(const TriangleMesh& m, int f) {
  const Eigen::Vector3d p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  FaceFrame fr;
  const double l1 = e1.norm();
  const Eigen::Vector3d u = e1 / l1;
  const Eigen::Vector3d nrm = e1.cross(e2);
  const Eigen::Vector3d v = nrm.cross(e1).normalized();
  fr.q[0] = Eigen::Vector2d::Zero();
  fr.q[1] = Eigen::Vector2d(l1, 0);
  fr.q[2] = Eigen::Vector2d(e2.dot(u), e2.dot(v));
  fr.solveMatrix.row(0) = 2 * fr.q[1].transpose();
  fr.solveMatrix.row(1) = 2 * fr.q[2].transpose();
  const double scale = e1.squaredNorm() + e2.squaredNorm();
  fr.wellConditioned = std::abs(fr.solveMatrix.determinant()) > 1e-10 * scale && nrm.norm() > 0;
  return fr;
}

// Distance from the point with barycentrics w to the virtual source of distances d at the corners.
double trilaterate(const FaceFrame& fr, const Eigen::Vector3d& w, const double d[3]) {
  if (!fr.wellConditioned) return w[0] * d[0] + w[1] * d[1] + w[2] * d[2];
  Eigen::Vector2d rhs;
  for (int k = 1; k <= 2; ++k) rhs[k - 1] = d[0] * d[0] - d[k] * d[k] + fr.q[k].squaredNorm();
  const Eigen::Vector2d S = fr.solveMatrix.inverse() * rhs;
  const Eigen::Vector2d y = w[0] * fr.q[0] + w[1] * fr.q[1] + w[2] * fr.q[2];
  return (S - y).norm();
}

}  // namespace

SurfaceDistance::SurfaceDistance(const TriangleMesh& mesh, const GeodesicTable& table) : mesh_(mesh), table_(table) {
  if (table.numVertices() != mesh.numVertices())
    throw InvalidArgument("surface distance: the table has " + std::to_string(table.numVertices()) +
                          " vertices, the mesh " + std::to_string(mesh.numVertices()));
}

double SurfaceDistance::operator()(const SurfacePoint& x, const SurfacePoint& y, PointDistanceScheme scheme) const {
  checkSurfacePoint(mesh_, x, "surface distance: first point");
  checkSurfacePoint(mesh_, y, "surface distance: second point");
  if (x.face == y.face) {
    Eigen::Vector3d px = Eigen::Vector3d::Zero(), py = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      px += x.bary[k] * mesh_.V.row(mesh_.F(x.face, k)).transpose();
      py += y.bary[k] * mesh_.V.row(mesh_.F(y.face, k)).transpose();
    }
    return (px - py).norm();
  }
  double d[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      d[i][j] = table_.distance(mesh_.F(x.face, i), mesh_.F(y.face, j));
      if (!std::isfinite(d[i][j])) return std::numeric_limits<double>::infinity();
    }
  double toY[3];
  if (scheme == PointDistanceScheme::TwoLayerBarycentric) {
    for (int i = 0; i < 3; ++i) toY[i] = y.bary[0] * d[i][0] + y.bary[1] * d[i][1] + y.bary[2] * d[i][2];
    return x.bary[0] * toY[0] + x.bary[1] * toY[1] + x.bary[2] * toY[2];
  }
  const FaceFrame fy = frameOf(mesh_, y.face), fx = frameOf(mesh_, x.face);
  for (int i = 0; i < 3; ++i) toY[i] = trilaterate(fy, y.bary, d[i]);
  return trilaterate(fx, x.bary, toY);
}

}  // namespace pssm
