#include "pssm/Mesh/SurfacePoint.h"

#include <cmath>
#include <limits>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

void checkSurfacePoint(const TriangleMesh& mesh, const SurfacePoint& p, const char* what) {
  if (p.face < 0 || p.face >= mesh.numFaces())
    throw InvalidArgument(std::string(what) + ": face " + std::to_string(p.face) + " is out of range (the mesh has " +
                          std::to_string(mesh.numFaces()) + " faces)");
  const auto& w = p.bary;
  if (!w.allFinite() || w.minCoeff() < -1e-9 || std::abs(w.sum() - 1.0) > 1e-6)
    throw InvalidArgument(std::string(what) + ": barycentric coordinates (" + std::to_string(w[0]) + ", " +
                          std::to_string(w[1]) + ", " + std::to_string(w[2]) + ") in face " +
                          std::to_string(p.face) + " must be non-negative and sum to 1");
}

Eigen::Vector3d surfacePosition(const TriangleMesh& mesh, const SurfacePoint& p) {
  checkSurfacePoint(mesh, p, "surface point");
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) x += p.bary[k] * mesh.V.row(mesh.F(p.face, k)).transpose();
  return x;
}

// Region classification of the closest point on a triangle (Voronoi regions of vertices, edges, face).
Eigen::Vector3d closestPointBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return {1 - t, t, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return {1 - t, 0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - t, t};
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return {1, 0, 0};  // zero-area face: its first vertex
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

SurfacePoint closestSurfacePoint(const TriangleMesh& mesh, const Eigen::Vector3d& p, double* distance) {
  if (mesh.numFaces() == 0) throw InvalidArgument("closest surface point: the mesh has no faces");
  if (!p.allFinite()) throw InvalidArgument("closest surface point: the query point is not finite");
  SurfacePoint best;
  double bestD2 = std::numeric_limits<double>::infinity();
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    // cheap reject: distance to the bounding sphere of the face
    const Eigen::Vector3d centre = (a + b + c) / 3.0;
    const double r = std::sqrt(std::max({(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()}));
    const double dc = (p - centre).norm() - r;
    if (dc > 0 && dc * dc >= bestD2) continue;
    const Eigen::Vector3d w = closestPointBarycentric(p, a, b, c);
    const double d2 = (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm();
    if (d2 < bestD2) { bestD2 = d2; best.face = f; best.bary = w; }
  }
  if (distance) *distance = std::sqrt(bestD2);
  return best;
}

}  // namespace pssm
