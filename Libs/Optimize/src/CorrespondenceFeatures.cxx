#include "pssm/Optimize/CorrespondenceFeatures.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "pssm/Common/Exceptions.h"

namespace pssm {

template <unsigned D>
void PositionFeature<D>::evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                                  Eigen::Ref<Matrix> J) const {
  const auto T = system.localToWorld(system.shapeOf(dom));
  const PointD<D> x = system.localPosition(dom, i);
  f = scale_ * applyTransform<D>(T, x);
  J = scale_ * T.template topLeftCorner<int(D), int(D)>();
}

template <unsigned D>
void NormalFeature<D>::evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                                Eigen::Ref<Matrix> J) const {
  const auto T = system.localToWorld(system.shapeOf(dom));
  const MatrixD<D> R = similarityRotation<D>(T.template topLeftCorner<int(D), int(D)>());
  const PointD<D> x = system.localPosition(dom, i);
  const auto& domain = system.domain(dom);
  f = scale_ * (R * domain.normal(x));
  J = scale_ * (R * domain.normalJacobian(x));
}

template <unsigned D>
DomainScaledFeature<D>::DomainScaledFeature(std::shared_ptr<const CorrespondenceFeature<D>> inner,
                                            std::vector<Vector> scales)
    : inner_(std::move(inner)), scales_(std::move(scales)) {
  if (!inner_) throw InvalidArgument("DomainScaledFeature: no feature");
  for (const auto& v : scales_)
    if (v.size() != inner_->rows())
      throw InvalidArgument("DomainScaledFeature: " + std::to_string(v.size()) + " scales for a feature of " +
                            std::to_string(inner_->rows()) + " rows");
}

template <unsigned D>
void DomainScaledFeature<D>::evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                                      Eigen::Ref<Matrix> J) const {
  const Vector& sc = scales_.at(std::size_t(system.typeOf(dom)));
  inner_->evaluate(system, dom, i, f, J);
  f.array() *= sc.array();
  J = sc.asDiagonal() * J;
}

template <unsigned D>
PointD<D> sphereLog(const PointD<D>& mu, const PointD<D>& n) {
  const double c = mu.dot(n);
  const PointD<D> w = n - c * mu;
  const double s = w.norm();
  if (s <= 1e-7 * std::abs(c)) {
    if (c > 0) return w / c;  // theta ~ s/c: log ~ w/c (error O(theta^3))
    return M_PI * sphereTangentBasis<D>(mu).col(0);  // antipodal: no unique log
  }
  return (std::atan2(s, c) / s) * w;
}

template <unsigned D>
MatrixD<D> sphereLogJacobian(const PointD<D>& mu, const PointD<D>& n) {
  // log = theta u, theta = atan2(s, c), c = mu.n, w = P n (P = I - mu mu^T), s = |w|, u = w/s:
  // dtheta/dn = (c u^T - s mu^T)/(s^2 + c^2), du/dn = (I - u u^T) P / s.
  const MatrixD<D> P = MatrixD<D>::Identity() - mu * mu.transpose();
  const double c = mu.dot(n);
  const PointD<D> w = P * n;
  const double s = w.norm();
  if (s <= 1e-7 * std::abs(c)) {
    if (c > 0) return P / c - w * mu.transpose() / (c * c);  // derivative of w/c
    return MatrixD<D>::Zero();  // antipodal: undefined
  }
  const PointD<D> u = w / s;
  const double theta = std::atan2(s, c);
  return u * (c * u.transpose() - s * mu.transpose()) / (s * s + c * c) +
         (theta / s) * (MatrixD<D>::Identity() - u * u.transpose()) * P;
}

template <unsigned D>
PointD<D> sphereExp(const PointD<D>& mu, const PointD<D>& v) {
  const double t = v.norm();
  if (t < 1e-300) return mu;
  return (std::cos(t) * mu + (std::sin(t) / t) * v).normalized();
}

template <unsigned D>
Eigen::Matrix<double, int(D), int(D) - 1> sphereTangentBasis(const PointD<D>& mu) {
  // Gram-Schmidt of the axes least aligned with mu first: well conditioned for every mu.
  std::array<int, D> order;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(mu[a]) < std::abs(mu[b]); });
  Eigen::Matrix<double, int(D), int(D) - 1> B;
  for (int k = 0; k + 1 < int(D); ++k) {
    PointD<D> e = PointD<D>::Unit(order[std::size_t(k)]);
    e -= e.dot(mu) * mu;
    for (int j = 0; j < k; ++j) e -= e.dot(B.col(j)) * B.col(j);
    B.col(k) = e.normalized();
  }
  return B;
}

template <unsigned D>
PointD<D> karcherMean(const std::vector<PointD<D>>& normals, KarcherResult* info, double tolerance, int maxIterations) {
  if (normals.empty()) throw InvalidArgument("karcherMean: no normals");
  KarcherResult r;
  PointD<D> sum = PointD<D>::Zero();
  for (const auto& n : normals) sum += n;
  PointD<D> mu = sum.norm() > 1e-12 * double(normals.size()) ? PointD<D>(sum.normalized()) : normals.front();
  for (r.iterations = 0; r.iterations <= maxIterations; ++r.iterations) {
    PointD<D> g = PointD<D>::Zero();
    for (const auto& n : normals) g += sphereLog<D>(mu, n);
    g /= double(normals.size());
    r.gradientNorm = g.norm();
    if (r.gradientNorm <= tolerance) {
      r.converged = true;
      break;
    }
    if (r.iterations == maxIterations) break;
    mu = sphereExp<D>(mu, g);
  }
  if (info) *info = r;
  return mu;
}

template <unsigned D>
PointD<D> NormalLogMapFeature<D>::worldNormal(const ParticleSystem<D>& system, int dom, int i) {
  const auto T = system.localToWorld(system.shapeOf(dom));
  const MatrixD<D> R = similarityRotation<D>(T.template topLeftCorner<int(D), int(D)>());
  return R * system.domain(dom).normal(system.localPosition(dom, i));
}

template <unsigned D>
void NormalLogMapFeature<D>::prepare(const ParticleSystem<D>& system) const {
  const int N = system.numShapes(), dps = system.domainsPerShape();
  mean_.resize(std::size_t(dps));
  basis_.resize(std::size_t(dps));
  for (int d = 0; d < dps; ++d) {
    const int n = system.numParticles(d);
    mean_[std::size_t(d)].resize(std::size_t(n));
    basis_[std::size_t(d)].resize(std::size_t(n));
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 0; i < n; ++i) {
      std::vector<PointD<D>> normals;
      normals.reserve(std::size_t(N));
      for (int s = 0; s < N; ++s) normals.push_back(worldNormal(system, system.domainIndex(s, d), i));
      const PointD<D> mu = karcherMean<D>(normals);
      mean_[std::size_t(d)][std::size_t(i)] = mu;
      basis_[std::size_t(d)][std::size_t(i)] = sphereTangentBasis<D>(mu);
    }
  }
}

template <unsigned D>
void NormalLogMapFeature<D>::evaluate(const ParticleSystem<D>& system, int dom, int i, Eigen::Ref<Vector> f,
                                      Eigen::Ref<Matrix> J) const {
  const int d = system.typeOf(dom);
  const auto T = system.localToWorld(system.shapeOf(dom));
  const MatrixD<D> R = similarityRotation<D>(T.template topLeftCorner<int(D), int(D)>());
  const PointD<D> x = system.localPosition(dom, i);
  const auto& domain = system.domain(dom);
  const PointD<D> n = R * domain.normal(x);
  const PointD<D>& mu = mean_[std::size_t(d)][std::size_t(i)];
  const Basis& B = basis_[std::size_t(d)][std::size_t(i)];
  f = scale_ * (B.transpose() * sphereLog<D>(mu, n));
  J = scale_ * (B.transpose() * sphereLogJacobian<D>(mu, n) * R * domain.normalJacobian(x));
}

template <unsigned D>
int FeatureShapeMatrix<D>::rowsOf(const FeatureList& features) {
  int rows = 0;
  for (const auto& f : features) rows += f->rows();
  return features.empty() ? int(D) : rows;
}

template <unsigned D>
FeatureShapeMatrix<D>::FeatureShapeMatrix(FeatureList features) : features_(std::move(features)) {
  if (features_.empty()) features_.push_back(std::make_shared<PositionFeature<D>>(1.0));
  for (const auto& f : features_) rowsPerParticle_ += f->rows();
}

template <unsigned D>
int FeatureShapeMatrix<D>::rowOf(const ParticleSystem<D>& system, int d, int i) const {
  int row = 0;
  for (int k = 0; k < d; ++k) row += system.numParticles(k) * rowsPerParticle_;
  return row + i * rowsPerParticle_;
}

template <unsigned D>
void FeatureShapeMatrix<D>::build(const ParticleSystem<D>& system) {
  const int N = system.numShapes(), dps = system.domainsPerShape();
  const int rows = system.particlesPerShape() * rowsPerParticle_;
  Y_.resize(rows, N);
  // Jacobian storage is kept between builds (reallocated only when the counts change): no heap
  // allocation per particle per iteration.
  J_.resize(std::size_t(system.numDomains()));
  for (const auto& f : features_) f->prepare(system);
#pragma omp parallel for schedule(dynamic, 1)
  for (int s = 0; s < N; ++s) {
    for (int d = 0; d < dps; ++d) {
      const int dom = system.domainIndex(s, d), n = system.numParticles(d);
      auto& Js = J_[std::size_t(dom)];
      Js.resize(std::size_t(n));
      for (auto& J : Js)
        if (J.rows() != rowsPerParticle_ || J.cols() != int(D)) J.resize(rowsPerParticle_, int(D));
      for (int i = 0; i < n; ++i) {
        int r = rowOf(system, d, i), local = 0;
        for (const auto& f : features_) {
          const int k = f->rows();
          f->evaluate(system, dom, i, Y_.col(s).segment(r, k), Js[std::size_t(i)].middleRows(local, k));
          r += k;
          local += k;
        }
      }
    }
  }
}

template class PositionFeature<2>;
template class PositionFeature<3>;
template class NormalFeature<2>;
template class NormalFeature<3>;
template class DomainScaledFeature<2>;
template class DomainScaledFeature<3>;
template class NormalLogMapFeature<2>;
template class NormalLogMapFeature<3>;
template PointD<2> sphereLog<2>(const PointD<2>&, const PointD<2>&);
template PointD<3> sphereLog<3>(const PointD<3>&, const PointD<3>&);
template MatrixD<2> sphereLogJacobian<2>(const PointD<2>&, const PointD<2>&);
template MatrixD<3> sphereLogJacobian<3>(const PointD<3>&, const PointD<3>&);
template PointD<2> sphereExp<2>(const PointD<2>&, const PointD<2>&);
template PointD<3> sphereExp<3>(const PointD<3>&, const PointD<3>&);
template Eigen::Matrix<double, 2, 1> sphereTangentBasis<2>(const PointD<2>&);
template Eigen::Matrix<double, 3, 2> sphereTangentBasis<3>(const PointD<3>&);
template PointD<2> karcherMean<2>(const std::vector<PointD<2>>&, KarcherResult*, double, int);
template PointD<3> karcherMean<3>(const std::vector<PointD<3>>&, KarcherResult*, double, int);
template class FeatureShapeMatrix<2>;
template class FeatureShapeMatrix<3>;

}  // namespace pssm
