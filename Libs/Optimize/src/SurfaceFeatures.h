#pragma once
// Per-vertex scalar fields as correspondence features (internal to Optimize; issue 13,
// docs/algorithms/landmark-features.md): geodesic distances to landmarks (dissertation Ch. 6,
// eqs. 2-3) and the reference's .fea / point-data attributes. 3D only.
#include <memory>
#include <vector>

#include "pssm/Mesh/SurfaceFields.h"
#include "pssm/Optimize/CorrespondenceFeatures.h"

namespace pssm {

/// Particle i of domain dom: the K fields of that domain's SurfaceFields at its local position
/// (located on the domain's surface mesh: its closest triangle), f_k = s_k v_k (or s_k log(v_k + h)
/// with applyLog, h the mesh's mean edge), J_k = s_k g_k^T P (or s_k g_k^T P / (v_k + h)), g_k the
/// field's surface gradient (FieldGradient) and P the projection on the domain's tangent plane at
/// the particle. s: the scales of the domain's type. Rows: the most fields of any domain; a domain
/// with fewer fills the rest with zeros (constant rows change no entropy). Values are intrinsic
/// (local geometry): the Procrustes transform does not enter.
class SurfaceFieldFeature final : public CorrespondenceFeature<3> {
public:
  struct Options {
    FieldGradient gradient = FieldGradient::Vertex;
    bool applyLog = false;
    std::vector<Vector> scales;  ///< per domain type, rows() entries
  };
  /// `fields`: one per domain (system domain index). InvalidArgument when one is missing or the
  /// scales do not have rows() entries per type.
  SurfaceFieldFeature(std::vector<std::shared_ptr<const SurfaceFields>> fields, Options options);
  int rows() const override { return rows_; }
  void evaluate(const ParticleSystem<3>& system, int dom, int i, Eigen::Ref<Vector> f,
                Eigen::Ref<Matrix> J) const override;
  /// Sizes the per-particle face guesses (LocatedSurface::locateNear: the located face is the
  /// same with or without them, so runs and resumes do not depend on them).
  void prepare(const ParticleSystem<3>& system) const override;
  /// The unscaled, untransformed field values at a local point of domain dom (for reports and tests).
  Vector values(int dom, const PointD<3>& x) const;
  const SurfaceFields& fields(int dom) const { return *fields_.at(std::size_t(dom)); }

private:
  std::vector<std::shared_ptr<const SurfaceFields>> fields_;
  Options options_;
  int rows_ = 0;
  mutable std::vector<std::vector<int>> guess_;  // per domain, per particle: its last face
};

}  // namespace pssm
