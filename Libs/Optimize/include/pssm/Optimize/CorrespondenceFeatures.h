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
  /// Called (serially) by FeatureShapeMatrix::build before any evaluate(): a feature whose value
  /// depends on the whole ensemble (the normal log map's per-particle Frechet mean) refreshes that
  /// frame here and holds it fixed until the next call, so that J is the derivative of f with the
  /// frame held fixed. Default: nothing.
  virtual void prepare(const ParticleSystem<D>& system) const { (void)system; }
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

/// Another feature with its rows scaled per domain type: f = s_d .* inner(f), J = diag(s_d) J_inner
/// (s_d: rows() scales of domain type d; zeros switch the feature off on that type while keeping
/// the rows per particle the same for every type -- constant zero rows change no entropy). The
/// reference's per-domain attributes (use_xyz, use_normals with attribute_scales) are these.
template <unsigned D>
class DomainScaledFeature final : public CorrespondenceFeature<D> {
public:
  /// scales: one vector of inner->rows() entries per domain type (InvalidArgument otherwise).
  DomainScaledFeature(std::shared_ptr<const CorrespondenceFeature<D>> inner, std::vector<Vector> scales);
  int rows() const override { return inner_->rows(); }
  void evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                Eigen::Ref<Matrix> J) const override;
  void prepare(const ParticleSystem<D>& system) const override { inner_->prepare(system); }

private:
  std::shared_ptr<const CorrespondenceFeature<D>> inner_;
  std::vector<Vector> scales_;
};

/// Log map of the unit sphere S^{D-1} at mu: the tangent vector at mu of length arccos(mu.n)
/// pointing to n (zero for n = mu). n = -mu has no unique log; the result then points along
/// the first axis orthogonal to mu, with length pi.
template <unsigned D>
PointD<D> sphereLog(const PointD<D>& mu, const PointD<D>& n);
/// d sphereLog(mu, n) / dn (D x D) for unit n != -mu, mu fixed (n varying in R^D; only its
/// tangential part matters for moves on the sphere).
template <unsigned D>
MatrixD<D> sphereLogJacobian(const PointD<D>& mu, const PointD<D>& n);
/// Exp map: the point reached from mu along tangent v after length |v|.
template <unsigned D>
PointD<D> sphereExp(const PointD<D>& mu, const PointD<D>& v);

struct KarcherResult {
  int iterations = 0;
  double gradientNorm = 0;  ///< |mean log_mu(n_k)| at the end
  bool converged = false;
};
/// Frechet (Karcher) mean on the unit sphere of unit vectors `normals`: minimiser of
/// sum_k d(mu, n_k)^2 by the fixed point mu <- exp_mu(mean_k log_mu(n_k)), started at the
/// normalised Euclidean mean (the first normal when that vanishes). Stops when the mean log is
/// below `tolerance` (radians) or after maxIterations.
template <unsigned D>
PointD<D> karcherMean(const std::vector<PointD<D>>& normals, KarcherResult* info = nullptr,
                      double tolerance = 1e-12, int maxIterations = 100);

/// An orthonormal basis (D x (D-1)) of the tangent space of the unit sphere at mu.
template <unsigned D>
Eigen::Matrix<double, int(D), int(D) - 1> sphereTangentBasis(const PointD<D>& mu);

/// Surface-normal entropy feature (dissertation Ch. 5, eqs. 3-6; docs/algorithms/normal-entropy.md):
/// scale * B_i^T Log_{mu_i}(n), the D-1 coordinates of the log map of the particle's world unit
/// normal n (rotation part of local->world times the domain normal) at mu_i, the Frechet mean on
/// the sphere of particle i's normals over all shapes, in an orthonormal basis B_i of the tangent
/// plane at mu_i. prepare() recomputes mu_i and B_i (once per iteration, as the chapter's "means of
/// the normals are updated after each full iteration"); within an iteration they are fixed and
/// J = scale * B_i^T dLog/dn R dn/dx, dn/dx the domain's normalJacobian (its shape operator).
template <unsigned D>
class NormalLogMapFeature final : public CorrespondenceFeature<D> {
public:
  explicit NormalLogMapFeature(double scale = 1.0) : scale_(scale) {}
  int rows() const override { return int(D) - 1; }
  void evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                Eigen::Ref<Matrix> J) const override;
  void prepare(const ParticleSystem<D>& system) const override;
  /// The frame of particle i of domain type d from the last prepare().
  const PointD<D>& mean(int d, int i) const { return mean_[std::size_t(d)][std::size_t(i)]; }
  /// The world unit normal of particle i of domain dom (what the mean is taken of).
  static PointD<D> worldNormal(const ParticleSystem<D>& system, int dom, int i);

private:
  using Basis = Eigen::Matrix<double, int(D), int(D) - 1>;
  double scale_;
  mutable std::vector<std::vector<PointD<D>>> mean_;  // per domain type, per particle
  mutable std::vector<std::vector<Basis>> basis_;
};

/// The shape matrix of a feature list and, per particle, J and J^T J (for the step model).
template <unsigned D>
class FeatureShapeMatrix {
public:
  using FeatureList = std::vector<std::shared_ptr<const CorrespondenceFeature<D>>>;
  /// Empty list: positions (scale 1).
  explicit FeatureShapeMatrix(FeatureList features = {});
  /// Rows per particle of a list (the sum of its features' rows).
  static int rowsOf(const FeatureList& features);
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
extern template class DomainScaledFeature<2>;
extern template class DomainScaledFeature<3>;
extern template class NormalLogMapFeature<2>;
extern template class NormalLogMapFeature<3>;
extern template class FeatureShapeMatrix<2>;
extern template class FeatureShapeMatrix<3>;

}  // namespace pssm
