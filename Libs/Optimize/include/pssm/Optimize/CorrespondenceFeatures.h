#pragma once
// What a particle contributes to its shape's column of the shape matrix: one or more features
// f (rows per particle) with their Jacobian J = df/dx_local (rows x D). The optimizer pulls a
// shape-space gradient back to a particle as J^T g. Positions are the default; surface normals
// (NormalFeature) and later geodesic distance-to-landmark features plug in without optimizer
// changes. See docs/algorithms/optimizer.md.
#include <memory>
#include <vector>

#include "pssm/Particles/ParticleSystem.h"

namespace pssm {

template <unsigned D>
class CorrespondenceFeature {
public:
  virtual ~CorrespondenceFeature() = default;
  /// Feature rows per particle.
  virtual int rows() const = 0;
  /// f (rows()) and J (rows() x D) for particle i of domain dom at its current position.
  virtual void evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                        Eigen::Ref<Matrix> J) const = 0;
};

/// scale * world position; J = scale * linear part of local->world.
template <unsigned D>
class PositionFeature final : public CorrespondenceFeature<D> {
public:
  explicit PositionFeature(double scale = 1.0) : scale_(scale) {}
  int rows() const override { return int(D); }
  void evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                Eigen::Ref<Matrix> J) const override;

private:
  double scale_;
};

/// scale * world unit normal (rotation part of local->world applied to the domain normal);
/// J = scale * R * dn/dx.
template <unsigned D>
class NormalFeature final : public CorrespondenceFeature<D> {
public:
  explicit NormalFeature(double scale = 1.0) : scale_(scale) {}
  int rows() const override { return int(D); }
  void evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                Eigen::Ref<Matrix> J) const override;

private:
  double scale_;
};

/// The shape matrix of a feature list and, per particle, J and J^T J (for the step model).
template <unsigned D>
class FeatureShapeMatrix {
public:
  using FeatureList = std::vector<std::shared_ptr<const CorrespondenceFeature<D>>>;
  /// Empty list: positions (scale 1).
  explicit FeatureShapeMatrix(FeatureList features = {});
  int rowsPerParticle() const { return rowsPerParticle_; }
  /// Rebuild Y (parallel over shapes, deterministic) and the Jacobians.
  void build(const ParticleSystem<D>& system);
  const Matrix& matrix() const { return Y_; }
  /// Row of particle i of domain type d in a column.
  int rowOf(const ParticleSystem<D>& system, int d, int i) const;
  /// Jacobian of particle i of domain dom (rowsPerParticle x D).
  const Matrix& jacobian(int dom, int i) const { return J_[std::size_t(dom)][std::size_t(i)]; }

private:
  FeatureList features_;
  int rowsPerParticle_ = 0;
  Matrix Y_;
  std::vector<std::vector<Matrix>> J_;
};

extern template class PositionFeature<2>;
extern template class PositionFeature<3>;
extern template class NormalFeature<2>;
extern template class NormalFeature<3>;
extern template class FeatureShapeMatrix<2>;
extern template class FeatureShapeMatrix<3>;

}  // namespace pssm
