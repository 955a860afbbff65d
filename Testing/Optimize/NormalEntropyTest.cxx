// Surface normals as correspondence features (issue 12 item 3; docs/algorithms/normal-entropy.md):
// the sphere's log/exp maps and their derivative, the Karcher mean of known normals, the
// reference's per-domain scaled attributes and the normal log-map feature against central
// differences on image (distance-transform) and mesh domains, and the block-sum term's gradient.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <random>

#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Optimize/CorrespondenceFeatures.h"
#include "pssm/Optimize/ShapeSpaceTerms.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

using namespace pssm;

namespace {

PointD<3> unitAt(double polar, double azimuth) {
  return PointD<3>(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar));
}

TransformD<3> similarity(double scale, double angle, const Vector3& axis, const Vector3& t) {
  TransformD<3> T = TransformD<3>::Identity();
  T.topLeftCorner<3, 3>() = scale * Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.topRightCorner<3, 1>() = t;
  return T;
}

// Three ellipsoid DTs (first-order distance) on 28^3 grids; similarities on shapes 1 and 2.
ParticleSystem<3> ellipsoidSystem() {
  ParticleSystem<3> ps(3, 1);
  for (int s = 0; s < 3; ++s) {
    const Vector3 r(8.0 + s, 6.0 - 0.5 * s, 5.0 + 0.3 * s);
    const auto g = ScalarGrid<3>::sample({28, 28, 28}, PointD<3>::Ones(), PointD<3>::Constant(-13.5),
                                         [&](const PointD<3>& x) {
                                           const PointD<3> q = x.cwiseQuotient(r);
                                           const double k = q.norm();
                                           return (k - 1.0) / (q.cwiseQuotient(r) / k).norm();
                                         });
    ps.setDomain(s, std::make_shared<ImplicitSurfaceDomain<3>>(g));
  }
  ps.setProcrustesTransform(1, similarity(1.7, 0.6, Vector3(1, 2, -1), Vector3(3, -2, 1)));
  ps.setProcrustesTransform(2, similarity(0.8, -0.3, Vector3(0, 1, 1), Vector3(-1, 0, 2)));
  std::vector<PositionsD<3>> pos;
  for (int s = 0; s < 3; ++s) {
    PositionsD<3> P(4, 3);
    P << 8 + s, 0, 0, 0, 6 - 0.5 * s, 0, 3, 3, 3.2, -4, 2, -2.5;
    for (int i = 0; i < 4; ++i) P.row(i) = ps.domain(s).project(P.row(i).transpose()).transpose();
    pos.push_back(P);
  }
  ps.setAllLocalPositions(pos);
  return ps;
}

// Two mesh ellipsoids (icospheres stretched differently), particles inside faces.
ParticleSystem<3> meshSystem() {
  ParticleSystem<3> ps(2, 1);
  std::vector<PositionsD<3>> pos;
  for (int s = 0; s < 2; ++s) {
    TriangleMesh m = pssm::testing::icosphere(8, 1.0);
    const Vector3 r(6.0 + 2 * s, 5.0, 4.0 - s);
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) m.V.row(v) = m.V.row(v).cwiseProduct(r.transpose());
    auto dom = std::make_shared<MeshSurfaceDomain>(m, MeshDomainOptions{}, "ellipsoid " + std::to_string(s));
    PositionsD<3> P(5, 3);
    for (int i = 0; i < 5; ++i) {
      const int f = 37 * i + 11 * s;
      const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      P.row(i) = (0.3 * a + 0.3 * b + 0.4 * c).transpose();
    }
    ps.setDomain(s, dom);
    pos.push_back(P);
  }
  ps.setProcrustesTransform(1, similarity(1.3, 0.4, Vector3(1, 0, 1), Vector3(0.5, 1, -1)));
  ps.setAllLocalPositions(pos);
  return ps;
}

/// Worst |J t - (f(x + h t) - f(x - h t)) / 2h| / max(1, |fd|) over the particles and the
/// directions `dirs(dom, i)` (axes for image domains, face tangents for mesh domains).
template <class Dirs>
double worstJacobianError(const CorrespondenceFeature<3>& feature, ParticleSystem<3>& ps, Dirs&& dirs, double h) {
  double worst = 0;
  const int rows = feature.rows();
  for (int dom = 0; dom < ps.numDomains(); ++dom)
    for (int i = 0; i < ps.numParticles(0); ++i) {
      Vector f(rows), fp(rows), fm(rows);
      Matrix J(rows, 3), Jd(rows, 3);
      feature.evaluate(ps, dom, i, f, J);
      const PointD<3> x = ps.localPosition(dom, i);
      for (const PointD<3>& t : dirs(dom, i)) {
        ps.setLocalPosition(dom, i, x + h * t);
        feature.evaluate(ps, dom, i, fp, Jd);
        ps.setLocalPosition(dom, i, x - h * t);
        feature.evaluate(ps, dom, i, fm, Jd);
        ps.setLocalPosition(dom, i, x);
        const Vector fd = (fp - fm) / (2 * h);
        worst = std::max(worst, (fd - J * t).norm() / std::max(1.0, fd.norm()));
      }
    }
  return worst;
}

std::vector<PointD<3>> axes(int, int) { return {PointD<3>::UnitX(), PointD<3>::UnitY(), PointD<3>::UnitZ()}; }

}  // namespace

TEST(SphereMaps, LogExpRoundTripAndLogLength) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int k = 0; k < 200; ++k) {
    const PointD<3> mu = PointD<3>(g(rng), g(rng), g(rng)).normalized();
    const PointD<3> n = PointD<3>(g(rng), g(rng), g(rng)).normalized();
    const PointD<3> v = sphereLog<3>(mu, n);
    EXPECT_NEAR(v.dot(mu), 0.0, 1e-12);
    EXPECT_NEAR(v.norm(), std::acos(std::clamp(mu.dot(n), -1.0, 1.0)), 1e-9);
    EXPECT_LT((sphereExp<3>(mu, v) - n).norm(), 1e-10);
  }
  // tiny angles: the series branch agrees with the exact one
  const PointD<3> mu = PointD<3>::UnitZ(), n = unitAt(1e-9, 0.7);
  EXPECT_LT((sphereLog<3>(mu, n) - 1e-9 * PointD<3>(std::cos(0.7), std::sin(0.7), 0)).norm(), 1e-20);
}

TEST(SphereMaps, LogJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const PointD<3> mu = PointD<3>(g(rng), g(rng), g(rng)).normalized();
    // angles from 1e-4 to ~3 rad (not antipodal)
    const double polar = k < 20 ? 1e-4 * (k + 1) : 3.0 * k / 200.0;
    const auto B = sphereTangentBasis<3>(mu);
    const PointD<3> n = std::cos(polar) * mu + std::sin(polar) * (B.col(0) * std::cos(k) + B.col(1) * std::sin(k));
    const MatrixD<3> J = sphereLogJacobian<3>(mu, n);
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      const PointD<3> e = PointD<3>::Unit(a);
      const PointD<3> fd = (sphereLog<3>(mu, n + h * e) - sphereLog<3>(mu, n - h * e)) / (2 * h);
      worst = std::max(worst, (fd - J.col(a)).norm());
    }
  }
  std::cout << "[measure] sphere log-map Jacobian vs central differences: worst " << worst << "\n";
  EXPECT_LT(worst, 1e-6);
}

TEST(SphereMaps, TangentBasisIsOrthonormalAndOrthogonalToMu) {
  for (const PointD<3>& mu : {PointD<3>(PointD<3>::UnitZ()), PointD<3>(PointD<3>(1, 1, 1).normalized()), unitAt(2.5, -1)}) {
    const auto B = sphereTangentBasis<3>(mu);
    EXPECT_LT((B.transpose() * B - Eigen::Matrix2d::Identity()).norm(), 1e-14);
    EXPECT_LT((B.transpose() * mu).norm(), 1e-14);
  }
  const auto b2 = sphereTangentBasis<2>(PointD<2>(0.6, 0.8));
  EXPECT_NEAR(b2.col(0).dot(PointD<2>(0.6, 0.8)), 0.0, 1e-15);
  EXPECT_NEAR(b2.col(0).norm(), 1.0, 1e-15);
}

TEST(KarcherMean, SymmetricSetAroundAPoleIsThePole) {
  const PointD<3> pole = PointD<3>(1, -2, 2).normalized();
  const auto B = sphereTangentBasis<3>(pole);
  std::vector<PointD<3>> normals;
  for (int k = 0; k < 7; ++k) {  // a ring at 0.9 rad, rotated off the axes
    const double a = 2 * M_PI * k / 7 + 0.3;
    normals.push_back(std::cos(0.9) * pole + std::sin(0.9) * (std::cos(a) * B.col(0) + std::sin(a) * B.col(1)));
  }
  KarcherResult info;
  const PointD<3> mu = karcherMean<3>(normals, &info);
  std::cout << "[measure] Karcher mean of a 7-ring: |mu - pole| " << (mu - pole).norm() << " after "
            << info.iterations << " iterations\n";
  EXPECT_TRUE(info.converged);
  EXPECT_LT((mu - pole).norm(), 1e-12);
}

TEST(KarcherMean, TwoPointsGiveTheGeodesicMidpointAndAnAsymmetricSetIsStationary) {
  const PointD<3> a = unitAt(0.2, 0.1), b = unitAt(1.4, 1.2);
  const PointD<3> mid = sphereExp<3>(a, 0.5 * sphereLog<3>(a, b));
  EXPECT_LT((karcherMean<3>({a, b}) - mid).norm(), 1e-12);
  // Not the normalised Euclidean mean in general; the mean log map vanishes at the result.
  const std::vector<PointD<3>> n = {unitAt(0.1, 0), unitAt(1.2, 0.5), unitAt(0.7, 2.9), unitAt(1.5, -1.0)};
  KarcherResult info;
  const PointD<3> mu = karcherMean<3>(n, &info);
  PointD<3> sum = PointD<3>::Zero(), g = PointD<3>::Zero();
  for (const auto& x : n) {
    sum += x;
    g += sphereLog<3>(mu, x);
  }
  EXPECT_TRUE(info.converged);
  EXPECT_LT(g.norm(), 1e-11);
  EXPECT_GT((mu - sum.normalized()).norm(), 1e-3);  // the Euclidean guess is not the answer
}

TEST(NormalAttributes, DomainScaledPositionAndNormalMatchCentralDifferences) {
  ParticleSystem<3> ps = ellipsoidSystem();
  Vector sx(3), sn(3);
  sx << 0.5, 2.0, 1.0;
  sn << 10.0, 3.0, 7.0;
  const DomainScaledFeature<3> xyz(std::make_shared<PositionFeature<3>>(1.0), {sx});
  const DomainScaledFeature<3> nrm(std::make_shared<NormalFeature<3>>(1.0), {sn});
  Vector f(3);
  Matrix J(3, 3);
  xyz.evaluate(ps, 1, 2, f, J);
  EXPECT_LT((f - sx.cwiseProduct(ps.worldPosition(1, 2))).norm(), 1e-12);
  nrm.evaluate(ps, 2, 1, f, J);
  EXPECT_LT((f - sn.cwiseProduct(NormalLogMapFeature<3>::worldNormal(ps, 2, 1))).norm(), 1e-12);
  const double ex = worstJacobianError(xyz, ps, axes, 1e-5), en = worstJacobianError(nrm, ps, axes, 1e-5);
  std::cout << "[measure] attribute features on DT domains, relative Jacobian error: xyz " << ex << ", normals " << en
            << "\n";
  EXPECT_LT(ex, 1e-8);
  EXPECT_LT(en, 1e-5);
  EXPECT_THROW(DomainScaledFeature<3>(std::make_shared<NormalFeature<3>>(1.0), {Vector::Ones(2)}), InvalidArgument);
}

TEST(NormalLogMapFeature, ValueIsTheLogMapAtTheKarcherMeanAndJacobianMatchesOnImageDomains) {
  ParticleSystem<3> ps = ellipsoidSystem();
  const NormalLogMapFeature<3> feature(10.0);
  feature.prepare(ps);
  for (int i = 0; i < ps.numParticles(0); ++i) {
    Vector2 sum = Vector2::Zero();
    for (int dom = 0; dom < 3; ++dom) {
      Vector f(2);
      Matrix J(2, 3);
      feature.evaluate(ps, dom, i, f, J);
      const PointD<3> n = NormalLogMapFeature<3>::worldNormal(ps, dom, i);
      EXPECT_NEAR(f.norm(), 10.0 * std::acos(std::clamp(n.dot(feature.mean(0, i)), -1.0, 1.0)), 1e-9);
      sum += f;
    }
    EXPECT_LT(sum.norm(), 1e-9) << "log maps at the Karcher mean sum to zero, particle " << i;
  }
  const double e = worstJacobianError(feature, ps, axes, 1e-5);
  std::cout << "[measure] normal log-map feature on DT domains, relative Jacobian error " << e << "\n";
  EXPECT_LT(e, 1e-5);
}

TEST(NormalLogMapFeature, JacobianMatchesCentralDifferencesOnMeshDomains) {
  ParticleSystem<3> ps = meshSystem();
  const NormalLogMapFeature<3> logMap(10.0);
  logMap.prepare(ps);
  const DomainScaledFeature<3> nrm(std::make_shared<NormalFeature<3>>(1.0), {Vector::Constant(3, 4.0)});
  // directions in the particle's face (the mesh normal is smooth inside a face)
  auto tangents = [&](int dom, int i) {
    const PointD<3> n = ps.domain(dom).normal(ps.localPosition(dom, i));
    const auto B = sphereTangentBasis<3>(n);
    return std::vector<PointD<3>>{B.col(0), B.col(1), (B.col(0) + B.col(1)).normalized()};
  };
  const double e = worstJacobianError(logMap, ps, tangents, 1e-6), en = worstJacobianError(nrm, ps, tangents, 1e-6);
  std::cout << "[measure] mesh domains, relative Jacobian error: normal log map " << e << ", scaled normal " << en
            << "\n";
  EXPECT_LT(e, 1e-5);
  EXPECT_LT(en, 1e-5);
}

TEST(BlockSumTerm, EnergyGradientMatchesCentralDifferences) {
  // 6 particles x (3 position + 2 log-map rows), 5 shapes; entropy + 0.7 * entropy
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  Matrix Y(30, 5);
  for (Eigen::Index r = 0; r < Y.rows(); ++r)
    for (Eigen::Index c = 0; c < Y.cols(); ++c) Y(r, c) = g(rng) * (r % 5 < 3 ? 3.0 : 0.5);
  BlockSumTerm term(5, {{0, 3, std::make_shared<EnsembleEntropyTerm>(), 1.0},
                        {3, 2, std::make_shared<EnsembleEntropyTerm>(), 0.7}});
  EXPECT_EQ(term.name(), "ensemble_entropy+ensemble_entropy");
  EXPECT_TRUE(term.usesRegularization());
  ShapeSpaceEvaluation ev, tmp;
  const double alpha = 0.3;
  term.evaluate(Y, alpha, ev);
  // the parts: the same as evaluating the gathered rows alone
  Matrix pos(18, 5), logs(12, 5);
  for (int p = 0; p < 6; ++p) {
    pos.middleRows(3 * p, 3) = Y.middleRows(5 * p, 3);
    logs.middleRows(2 * p, 2) = Y.middleRows(5 * p + 3, 2);
  }
  EnsembleEntropyTerm a, b;
  ShapeSpaceEvaluation ea, eb;
  a.evaluate(pos, alpha, ea);
  b.evaluate(logs, alpha, eb);
  EXPECT_NEAR(ev.energy, ea.energy + 0.7 * eb.energy, 1e-10 * std::abs(ev.energy));
  EXPECT_LT((ev.curvature - ea.curvature - 0.7 * eb.curvature).norm(), 1e-12);
  double worst = 0;
  const double h = 1e-6;
  // entries of both blocks, of the first, a middle and the last particle, in every column
  const std::vector<std::pair<int, int>> entries = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {12, 0},
                                                    {13, 2}, {16, 4}, {25, 1}, {27, 3}, {28, 0}, {29, 4}};
  for (const auto& [r, c] : entries) {
    Matrix Yp = Y, Ym = Y;
    Yp(r, c) += h;
    Ym(r, c) -= h;
    term.evaluate(Yp, alpha, tmp);
    const double ep = tmp.energy;
    term.evaluate(Ym, alpha, tmp);
    worst = std::max(worst, std::abs((ep - tmp.energy) / (2 * h) - ev.gradient(r, c)));
  }
  std::cout << "[measure] block-sum term gradient vs central differences: worst " << worst
            << " (largest entry " << ev.gradient.cwiseAbs().maxCoeff() << ")\n";
  EXPECT_LT(worst, 1e-6 * std::max(1.0, ev.gradient.cwiseAbs().maxCoeff()));
  EXPECT_THROW(BlockSumTerm(5, {{0, 3, std::make_shared<EnsembleEntropyTerm>(), 1.0},
                                {2, 3, std::make_shared<EnsembleEntropyTerm>(), 1.0}}),
               InvalidArgument);
}
