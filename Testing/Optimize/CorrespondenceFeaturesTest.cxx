// Correspondence features: value and Jacobian of the position and normal features against
// finite differences, under a Procrustes similarity (rotation, scale, translation).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "pssm/Optimize/CorrespondenceFeatures.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

using namespace pssm;

namespace {
// Two ellipsoid DTs (first-order distance) on 28^3 grids, a similarity on shape 1.
ParticleSystem<3> ellipsoidSystem() {
  ParticleSystem<3> ps(2, 1);
  for (int s = 0; s < 2; ++s) {
    const Vector3 r(8.0 + s, 6.0, 5.0);
    const auto g = ScalarGrid<3>::sample({28, 28, 28}, PointD<3>::Ones(), PointD<3>::Constant(-13.5),
                                         [&](const PointD<3>& x) {
                                           const PointD<3> q = x.cwiseQuotient(r);
                                           const double k = q.norm();
                                           return (k - 1.0) / (q.cwiseQuotient(r) / k).norm();
                                         });
    ps.setDomain(s, std::make_shared<ImplicitSurfaceDomain<3>>(g));
  }
  TransformD<3> T = TransformD<3>::Identity();
  T.topLeftCorner<3, 3>() = 1.7 * Eigen::AngleAxisd(0.6, Vector3(1, 2, -1).normalized()).toRotationMatrix();
  T.topRightCorner<3, 1>() = Vector3(3, -2, 1);
  ps.setProcrustesTransform(1, T);
  PositionsD<3> P(3, 3);
  P << 8, 0, 0, 0, 6, 0, 3, 3, 3.2;
  PositionsD<3> Q = P;
  Q(0, 0) = 9;
  ps.setAllLocalPositions({P, Q});
  return ps;
}

template <class F>
void checkJacobian(const CorrespondenceFeature<3>& feature, ParticleSystem<3>& ps, double tol, F&& expectValue) {
  for (int dom = 0; dom < 2; ++dom)
    for (int i = 0; i < ps.numParticles(0); ++i) {
      Vector f(feature.rows());
      Matrix J(feature.rows(), 3);
      feature.evaluate(ps, dom, i, f, J);
      expectValue(dom, i, f);
      const PointD<3> x = ps.localPosition(dom, i);
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-5;
        Vector fp(feature.rows()), fm(feature.rows());
        Matrix Jd(feature.rows(), 3);
        ps.setLocalPosition(dom, i, x + h * PointD<3>::Unit(k));
        feature.evaluate(ps, dom, i, fp, Jd);
        ps.setLocalPosition(dom, i, x - h * PointD<3>::Unit(k));
        feature.evaluate(ps, dom, i, fm, Jd);
        ps.setLocalPosition(dom, i, x);
        const Vector fd = (fp - fm) / (2 * h);
        EXPECT_LT((fd - J.col(k)).norm(), tol * std::max(1.0, fd.norm()))
            << "domain " << dom << " particle " << i << " axis " << k << ": fd " << fd.transpose() << " J "
            << J.col(k).transpose();
      }
    }
}
}  // namespace

TEST(CorrespondenceFeatures, PositionFeatureIsScaledWorldPosition) {
  ParticleSystem<3> ps = ellipsoidSystem();
  const PositionFeature<3> feature(0.5);
  checkJacobian(feature, ps, 1e-8, [&](int dom, int i, const Vector& f) {
    EXPECT_LT((f - 0.5 * ps.worldPosition(dom, i)).norm(), 1e-12);
  });
}

TEST(CorrespondenceFeatures, NormalFeatureIsTheRotatedUnitNormal) {
  ParticleSystem<3> ps = ellipsoidSystem();
  const NormalFeature<3> feature(2.0);
  checkJacobian(feature, ps, 1e-5, [&](int dom, int i, const Vector& f) {
    EXPECT_NEAR(f.norm(), 2.0, 1e-12);  // scale * a unit vector: the similarity's scale is removed
    const MatrixD<3> R = similarityRotation<3>(ps.localToWorld(dom).topLeftCorner<3, 3>());
    EXPECT_LT((f - 2.0 * R * ps.domain(dom).normal(ps.localPosition(dom, i))).norm(), 1e-12);
  });
}
