#pragma once
// A point on a triangle mesh surface: a face and barycentric coordinates (summing to 1, each in
// [0, 1]), and the closest-surface-point query used to place landmarks and curve samples.
#include <Eigen/Core>

#include "pssm/Common/TriangleMesh.h"

namespace pssm {

struct SurfacePoint {
  int face = -1;
  Eigen::Vector3d bary = Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3);  ///< weights of F(face, 0..2)
};

/// 3D position of a surface point. Throws InvalidArgument when the face is out of range or the
/// barycentrics are not finite, non-negative (to -1e-9) and summing to 1 (to 1e-6).
Eigen::Vector3d surfacePosition(const TriangleMesh& mesh, const SurfacePoint& p);
/// Check a surface point against `mesh` (same rules; the message names `what`).
void checkSurfacePoint(const TriangleMesh& mesh, const SurfacePoint& p, const char* what);

/// The point of triangle (a, b, c) closest to p, as barycentric weights of a, b, c.
Eigen::Vector3d closestPointBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                        const Eigen::Vector3d& c);

/// The surface point closest to p (exhaustive over the faces, O(F); ties go to the lowest face
/// index). `distance`, when given, receives the Euclidean distance from p to it.
SurfacePoint closestSurfacePoint(const TriangleMesh& mesh, const Eigen::Vector3d& p, double* distance = nullptr);

}  // namespace pssm
