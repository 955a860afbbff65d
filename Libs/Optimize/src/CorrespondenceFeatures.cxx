#include "pssm/Optimize/CorrespondenceFeatures.h"

#include <Eigen/LU>
#include <cmath>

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
template class FeatureShapeMatrix<2>;
template class FeatureShapeMatrix<3>;

}  // namespace pssm
