#pragma once
// Per-vertex scalar fields on a located surface mesh (geodesic distances to landmarks, .fea files,
// point-data arrays of a mesh), evaluated at any surface point with a surface gradient: the value
// is the linear (barycentric) interpolant on the triangle the point lies on; the gradient is
// either that interpolant's own gradient (constant on each face, so it jumps at every edge) or,
// by default, the barycentric interpolant of per-vertex gradients (the area-weighted mean of the
// incident faces' gradients, projected on the vertex's tangent plane), which is continuous
// across edges, so a particle's steps do not chatter when it crosses one.
// docs/algorithms/landmark-features.md.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pssm/Mesh/LocatedSurface.h"

namespace pssm {

enum class FieldGradient {
  Vertex,  ///< interpolated per-vertex gradients (continuous across edges; default)
  Face,    ///< the gradient of the linear interpolant (the exact derivative; piecewise constant)
};

class SurfaceFields {
public:
  /// `values`: numVertices x K (K >= 1) finite numbers; `names`: K names (for messages). Throws
  /// InvalidArgument when the sizes do not fit or a value is not finite (naming field and vertex).
  SurfaceFields(std::shared_ptr<const LocatedSurface> surface, Eigen::MatrixXd values, std::vector<std::string> names);

  int numFields() const { return int(values_.cols()); }
  const LocatedSurface& surface() const { return *surface_; }
  const std::shared_ptr<const LocatedSurface>& surfacePtr() const { return surface_; }
  const Eigen::MatrixXd& values() const { return values_; }
  const std::vector<std::string>& names() const { return names_; }
  /// Per-vertex gradients: row v holds the K gradients (3 numbers each, field-major).
  const Eigen::MatrixXd& vertexGradients() const { return vertexGradients_; }

  /// Values f (K) and gradients G (K x 3, one row per field) at x, located on `face`
  /// (LocatedSurface::locate); x is taken at its closest point of that triangle.
  void evaluate(const Eigen::Vector3d& x, int face, FieldGradient mode, Eigen::Ref<Eigen::VectorXd> f,
                Eigen::Ref<Eigen::MatrixXd> G) const;
  /// The same, locating x first (its closest face).
  void evaluate(const Eigen::Vector3d& x, FieldGradient mode, Eigen::Ref<Eigen::VectorXd> f,
                Eigen::Ref<Eigen::MatrixXd> G) const;

private:
  std::shared_ptr<const LocatedSurface> surface_;
  Eigen::MatrixXd values_;
  std::vector<std::string> names_;
  Eigen::MatrixXd vertexGradients_;
};

}  // namespace pssm
