#include "pssm/Mesh/SurfaceFields.h"

#include <cmath>

#include <Eigen/Geometry>

#include "pssm/Common/Exceptions.h"

namespace pssm {

SurfaceFields::SurfaceFields(std::shared_ptr<const LocatedSurface> surface, Eigen::MatrixXd values,
                             std::vector<std::string> names)
    : surface_(std::move(surface)), values_(std::move(values)), names_(std::move(names)) {
  if (!surface_) throw InvalidArgument("surface fields without a surface");
  const TriangleMesh& m = surface_->mesh();
  const int nv = m.numVertices(), K = int(values_.cols());
  if (values_.rows() != nv)
    throw InvalidArgument("surface fields: " + std::to_string(values_.rows()) + " values per field for a mesh of " +
                          std::to_string(nv) + " vertices");
  if (K < 1) throw InvalidArgument("surface fields: no field");
  if (int(names_.size()) != K)
    throw InvalidArgument("surface fields: " + std::to_string(names_.size()) + " names for " + std::to_string(K) +
                          " fields");
  for (int k = 0; k < K; ++k)
    for (int v = 0; v < nv; ++v)
      if (!std::isfinite(values_(v, k)))
        throw InvalidArgument("surface field '" + names_[std::size_t(k)] + "': vertex " + std::to_string(v) +
                              " has a value that is not a finite number");
  // per-vertex gradients: area-weighted mean of the incident faces' interpolant gradients,
  // projected on the tangent plane of the area-weighted vertex normal
  vertexGradients_ = Eigen::MatrixXd::Zero(nv, 3 * K);
  Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(nv, 3);
  Eigen::VectorXd area = Eigen::VectorXd::Zero(nv);
  for (int f = 0; f < m.numFaces(); ++f) {
    const FaceFrame& fr = surface_->frame(f);
    if (!fr.wellConditioned) continue;
    const Eigen::Vector3d p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
    const Eigen::Vector3d an = 0.5 * (p1 - p0).cross(p2 - p0);
    const double a = an.norm();
    Eigen::Vector3d g[3];
    fr.baryGradients(g);
    for (int c = 0; c < 3; ++c) {
      const int v = m.F(f, c);
      area[v] += a;
      normals.row(v) += an.transpose();
      for (int k = 0; k < K; ++k) {
        const Eigen::Vector3d gf = values_(m.F(f, 0), k) * g[0] + values_(m.F(f, 1), k) * g[1] + values_(m.F(f, 2), k) * g[2];
        vertexGradients_.block(v, 3 * k, 1, 3) += a * gf.transpose();
      }
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (!(area[v] > 0)) continue;
    const Eigen::Vector3d n = normals.row(v).transpose();
    const Eigen::Vector3d un = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    for (int k = 0; k < K; ++k) {
      Eigen::Vector3d g = vertexGradients_.block(v, 3 * k, 1, 3).transpose() / area[v];
      g -= un.dot(g) * un;
      vertexGradients_.block(v, 3 * k, 1, 3) = g.transpose();
    }
  }
}

void SurfaceFields::evaluate(const Eigen::Vector3d& x, int face, FieldGradient mode, Eigen::Ref<Eigen::VectorXd> f,
                             Eigen::Ref<Eigen::MatrixXd> G) const {
  const TriangleMesh& m = surface_->mesh();
  if (face < 0 || face >= m.numFaces())
    throw InvalidArgument("surface fields: face " + std::to_string(face) + " is not a face of the mesh");
  const int K = numFields();
  const Eigen::Vector3d w = surface_->barycentrics(face, x);
  const int v[3] = {m.F(face, 0), m.F(face, 1), m.F(face, 2)};
  f = w[0] * values_.row(v[0]).transpose() + w[1] * values_.row(v[1]).transpose() + w[2] * values_.row(v[2]).transpose();
  if (mode == FieldGradient::Vertex) {
    for (int k = 0; k < K; ++k)
      G.row(k) = w[0] * vertexGradients_.block(v[0], 3 * k, 1, 3) + w[1] * vertexGradients_.block(v[1], 3 * k, 1, 3) +
                 w[2] * vertexGradients_.block(v[2], 3 * k, 1, 3);
    return;
  }
  const FaceFrame& fr = surface_->frame(face);
  if (!fr.wellConditioned) {
    G.setZero();
    return;
  }
  Eigen::Vector3d g[3];
  fr.baryGradients(g);
  for (int k = 0; k < K; ++k)
    G.row(k) = (values_(v[0], k) * g[0] + values_(v[1], k) * g[1] + values_(v[2], k) * g[2]).transpose();
}

void SurfaceFields::evaluate(const Eigen::Vector3d& x, FieldGradient mode, Eigen::Ref<Eigen::VectorXd> f,
                             Eigen::Ref<Eigen::MatrixXd> G) const {
  const int face = surface_->locate(x);
  if (face < 0) throw InvalidArgument("surface fields: the point is not finite");
  evaluate(x, face, mode, f, G);
}

}  // namespace pssm
