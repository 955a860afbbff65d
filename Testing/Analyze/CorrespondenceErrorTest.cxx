// Correspondence error against ground truth (docs/algorithms/correspondence-error.md): exact
// values on constructed cohorts, invariance to a per-shape similarity and to units, coverage.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pssm/Analyze/CorrespondenceError.h"

using namespace pssm;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Ellipse (a, b) points at parameters theta, rotated by `angle`, scaled by `scale`, moved by (tx, ty).
PointMatrix ellipse(const std::vector<double>& theta, double a, double b, double angle = 0, double scale = 1,
                    double tx = 0, double ty = 0) {
  PointMatrix p(Eigen::Index(theta.size()), 2);
  const double c = std::cos(angle), s = std::sin(angle);
  for (std::size_t k = 0; k < theta.size(); ++k) {
    const double x = a * std::cos(theta[k]), y = b * std::sin(theta[k]);
    p(Eigen::Index(k), 0) = scale * (c * x - s * y) + tx;
    p(Eigen::Index(k), 1) = scale * (s * x + c * y) + ty;
  }
  return p;
}

std::vector<double> uniformAngles(int n, double offset = 0.5) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) t[std::size_t(k)] = 2 * kPi * (k + offset) / n;
  return t;
}

// Fibonacci ellipsoid points (the generator's ground truth layout).
PointMatrix fibonacciEllipsoid(int n, double a, double b, double c) {
  PointMatrix p(n, 3);
  for (int k = 0; k < n; ++k) {
    const double z = 1 - (2.0 * k + 1) / n, phi = k * kPi * (3 - std::sqrt(5.0)), r = std::sqrt(1 - z * z);
    p(k, 0) = a * r * std::cos(phi);
    p(k, 1) = b * r * std::sin(phi);
    p(k, 2) = c * z;
  }
  return p;
}

PointMatrix everyOther(const PointMatrix& g, int step, int shift = 0) {
  const Eigen::Index n = g.rows(), m = n / step;
  PointMatrix p(m, g.cols());
  for (Eigen::Index i = 0; i < m; ++i) p.row(i) = g.row((step * i + shift) % n);
  return p;
}

double meanNearest(const PointMatrix& p) {
  double sum = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < p.rows(); ++j)
      if (j != i) best = std::min(best, (p.row(i) - p.row(j)).norm());
    sum += best;
  }
  return sum / double(p.rows());
}

// A similarity of 2D points: rotate by angle, scale, translate.
PointMatrix similarity2d(const PointMatrix& p, double angle, double scale, double tx, double ty) {
  Eigen::Matrix2d R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  PointMatrix q = (scale * (p * R.transpose())).eval();
  q.col(0).array() += tx;
  q.col(1).array() += ty;
  return q;
}

// A small irregular cohort: ellipses of different radii and poses, particles near (not at) the
// ground truth, at shape-dependent offsets in parameter.
void irregularCohort(std::vector<PointMatrix>& particles, std::vector<PointMatrix>& truth) {
  const std::vector<double> a = {10, 12, 9, 14, 11}, b = {6, 5, 7, 6.5, 4};
  const auto gtAngles = uniformAngles(96);
  for (std::size_t s = 0; s < a.size(); ++s) {
    std::vector<double> t = uniformAngles(24, 0.5);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] += 0.08 * std::sin(1.7 * double(i) + 2.3 * double(s));
    const double angle = 0.3 * double(s), scale = 1 + 0.2 * double(s), tx = 5.0 * double(s), ty = -3.0 * double(s);
    truth.push_back(ellipse(gtAngles, a[s], b[s], angle, scale, tx, ty));
    particles.push_back(ellipse(t, a[s], b[s], angle, scale, tx, ty));
  }
}

}  // namespace

TEST(CorrespondenceError, ParticlesAtTheSameGroundTruthPointsOnEveryShapeGiveZero) {
  // 2D: ellipses in different poses and sizes; particles = every third ground-truth point.
  {
    std::vector<PointMatrix> p, g;
    const auto t = uniformAngles(120);
    for (int s = 0; s < 6; ++s) {
      g.push_back(ellipse(t, 8 + s, 5 + 0.5 * s, 0.4 * s, 1 + 0.1 * s, 3.0 * s, 1.0 - s));
      p.push_back(everyOther(g.back(), 3));
    }
    const auto r = computeCorrespondenceError(p, g);
    ASSERT_TRUE(r.available);
    EXPECT_EQ(r.particles, 40);
    EXPECT_EQ(r.groundTruthPoints, 120);
    EXPECT_LT(r.max, 1e-9);
    EXPECT_LT(r.median, 1e-9);
    EXPECT_GT(r.meanSpacing, 0);
    for (int s = 0; s < 6; ++s) EXPECT_EQ(r.uncoveredFraction(s), 0.0) << s;
  }
  // 3D: the generator's ellipsoid layout, 512 ground-truth points, 128 particles.
  {
    std::vector<PointMatrix> p, g;
    for (int s = 0; s < 5; ++s) {
      g.push_back(fibonacciEllipsoid(512, 12 + s, 10 - 0.5 * s, 7 + 0.3 * s));
      p.push_back(everyOther(g.back(), 4, 1));
    }
    const auto r = computeCorrespondenceError(p, g);
    EXPECT_EQ(r.dims, 3);
    EXPECT_LT(r.max, 1e-9);
  }
}

TEST(CorrespondenceError, IndexShiftedByKOnOneShapeGivesTheAnalyticSpread) {
  // Ground truth: exact similarity copies of one non-symmetric outline B (so the reference is a
  // similarity copy of B and the figure can be computed in B's frame). On shape `t` every particle
  // sits k ground-truth rows further on; elsewhere on its own row. For particle i the mapped
  // positions are B[i] (N-1 times) and B[i+k] once: mean B[i] + d/N, RMS spread |d| sqrt(N-1)/N.
  const int n = 90, N = 7, t = 3, k = 2, step = 3;
  std::vector<double> theta = uniformAngles(n);
  PointMatrix B(n, 2);
  for (int j = 0; j < n; ++j) {
    const double rho = 10 + 2 * std::cos(2 * theta[std::size_t(j)]) + std::sin(3 * theta[std::size_t(j)]);
    B(j, 0) = rho * std::cos(theta[std::size_t(j)]);
    B(j, 1) = 0.7 * rho * std::sin(theta[std::size_t(j)]);
  }
  std::vector<PointMatrix> p, g;
  for (int s = 0; s < N; ++s) {
    g.push_back(similarity2d(B, 0.5 * s, 1 + 0.25 * s, 2.0 * s, -4.0 * s));
    p.push_back(everyOther(g.back(), step, s == t ? k : 0));
  }
  const auto r = computeCorrespondenceError(p, g);
  const Eigen::Index m = n / step;
  PointMatrix mu(m, 2);
  Vector spread(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::RowVector2d d = B.row((step * i + k) % n) - B.row(step * i);
    mu.row(i) = B.row(step * i) + d / N;
    spread(i) = d.norm() * std::sqrt(double(N - 1)) / N;
  }
  const double h = meanNearest(mu);
  ASSERT_EQ(r.error.size(), m);
  for (Eigen::Index i = 0; i < m; ++i) EXPECT_NEAR(r.error(i), spread(i) / h, 1e-7 * spread(i) / h + 1e-9) << i;
  EXPECT_GT(r.median, 0.05);  // a real error, not a rounding residue
  // The shifted shape is the worst for every particle and has the largest shape error.
  for (Eigen::Index i = 0; i < m; ++i) EXPECT_EQ(r.worstShape[std::size_t(i)], t);
  Eigen::Index worst = 0;
  r.shapeError.maxCoeff(&worst);
  EXPECT_EQ(worst, t);
}

TEST(CorrespondenceError, BetweenGroundTruthPointsTheParameterIsInterpolated) {
  // Axis-aligned ellipses of different radii; particle i on shape s at parameter
  // phi_i + delta_s, delta_s up to 0.45 ground-truth spacings (so the nearest ground-truth point
  // is not the answer). Ellipses are affine images of each other at equal parameter, so the true
  // landing position of particle i on shape s is the reference ellipse at phi_i + delta_s.
  const int n = 128, m = 32, N = 5;
  const std::vector<double> a = {10, 13, 11, 9, 12}, b = {5, 6, 7, 4.5, 5.5};
  const std::vector<double> frac = {-0.45, -0.2, 0.0, 0.3, 0.45};
  const auto gtAngles = uniformAngles(n);
  const double dt = 2 * kPi / n;
  std::vector<PointMatrix> p, g;
  for (int s = 0; s < N; ++s) {
    std::vector<double> t(m);
    for (int i = 0; i < m; ++i) t[std::size_t(i)] = gtAngles[std::size_t(4 * i)] + frac[std::size_t(s)] * dt;
    g.push_back(ellipse(gtAngles, a[std::size_t(s)], b[std::size_t(s)]));
    p.push_back(ellipse(t, a[std::size_t(s)], b[std::size_t(s)]));
  }
  const auto r = computeCorrespondenceError(p, g);
  // The reference is an axis-aligned ellipse (A cos, B sin) at the ground-truth parameters.
  Vector cosT(n), sinT(n);
  for (int j = 0; j < n; ++j) {
    cosT(j) = std::cos(gtAngles[std::size_t(j)]);
    sinT(j) = std::sin(gtAngles[std::size_t(j)]);
  }
  const double A = r.reference.col(0).dot(cosT) / cosT.squaredNorm();
  const double Bv = r.reference.col(1).dot(sinT) / sinT.squaredNorm();
  ASSERT_LT((r.reference.col(0) - A * cosT).cwiseAbs().maxCoeff(), 1e-8 * A);
  ASSERT_LT((r.reference.col(1) - Bv * sinT).cwiseAbs().maxCoeff(), 1e-8 * A);
  PointMatrix mu = PointMatrix::Zero(m, 2);
  std::vector<PointMatrix> truePos;
  for (int s = 0; s < N; ++s) {
    std::vector<double> t(m);
    for (int i = 0; i < m; ++i) t[std::size_t(i)] = gtAngles[std::size_t(4 * i)] + frac[std::size_t(s)] * dt;
    truePos.push_back(ellipse(t, A, Bv));
    mu += truePos.back() / N;
  }
  const double h = meanNearest(mu);
  for (int i = 0; i < m; ++i) {
    double sum = 0;
    for (int s = 0; s < N; ++s) sum += (truePos[std::size_t(s)].row(i) - mu.row(i)).squaredNorm();
    const double expected = std::sqrt(sum / N) / h;
    EXPECT_NEAR(r.error(i), expected, 0.01 * expected) << i;
  }
  // The nearest ground-truth point is the same row on every shape here (|offset| < 1/2 spacing),
  // so a nearest-point figure would say 0; the true spread is about 0.08 particle spacings.
  EXPECT_GT(r.median, 0.05);
  EXPECT_LT(r.median, 0.2);
}

TEST(CorrespondenceError, ASimilarityOfOneShapesParticlesAndGroundTruthChangesNothing) {
  std::vector<PointMatrix> p, g;
  irregularCohort(p, g);
  const auto before = computeCorrespondenceError(p, g);
  ASSERT_GT(before.median, 0.01);
  auto p2 = p, g2 = g;
  p2[2] = similarity2d(p[2], 2.1, 3.7, -40, 17);
  g2[2] = similarity2d(g[2], 2.1, 3.7, -40, 17);
  const auto after = computeCorrespondenceError(p2, g2);
  for (Eigen::Index i = 0; i < before.error.size(); ++i)
    EXPECT_NEAR(after.error(i), before.error(i), 1e-8 * (1 + before.error(i))) << i;
  EXPECT_NEAR(after.median, before.median, 1e-8);
  EXPECT_NEAR(after.uncoveredFraction(2), before.uncoveredFraction(2), 1e-12);
  EXPECT_NEAR(after.largestGap(2), before.largestGap(2), 1e-8);
  // Moving the particles alone is a different cohort: the figure must notice.
  auto p3 = p;
  p3[2] = similarity2d(p[2], 0.3, 1.0, 0, 0);
  EXPECT_GT(computeCorrespondenceError(p3, g).max, before.max + 0.5);
}

TEST(CorrespondenceError, AMirroredShapeIsHandledWhenTheReferenceComesFromTheUnmirroredGroundTruth) {
  // pssm-groom's reflect step mirrors a shape: its particles and (moved into their frame) its
  // ground truth are mirror images of the others. Procrustes cannot undo a mirror, so the
  // reference is built from the ground truth as generated; the local interpolation maps mirrored
  // points as well as any other affine image.
  std::vector<PointMatrix> p, g;
  irregularCohort(p, g);
  const auto before = computeCorrespondenceError(p, g);
  auto pm = p, gm = g;
  pm[1].col(0) *= -1;
  gm[1].col(0) *= -1;
  const auto mirrored = computeCorrespondenceError(pm, gm, {}, g);
  for (Eigen::Index i = 0; i < before.error.size(); ++i)
    EXPECT_NEAR(mirrored.error(i), before.error(i), 1e-8 * (1 + before.error(i))) << i;
  // Built from the mirrored sets instead, the reference is a blur of an outline and its mirror.
  EXPECT_GT(std::abs(computeCorrespondenceError(pm, gm).median - before.median), 1e-3);
}

TEST(CorrespondenceError, ScalingEverythingByFourLeavesTheFigureUnchanged) {
  std::vector<PointMatrix> p, g;
  irregularCohort(p, g);
  const auto before = computeCorrespondenceError(p, g);
  for (auto& x : p) x *= 4;
  for (auto& x : g) x *= 4;
  const auto after = computeCorrespondenceError(p, g);
  EXPECT_NEAR(after.meanSpacing, 4 * before.meanSpacing, 1e-9 * after.meanSpacing);  // the reference keeps the size
  for (Eigen::Index i = 0; i < before.error.size(); ++i)
    EXPECT_NEAR(after.error(i), before.error(i), 1e-8 * (1 + before.error(i))) << i;
  EXPECT_NEAR(after.p90, before.p90, 1e-8);
  for (int s = 0; s < before.shapes; ++s) {
    EXPECT_NEAR(after.shapeSpacing(s), 4 * before.shapeSpacing(s), 1e-9 * after.shapeSpacing(s));
    EXPECT_EQ(after.uncoveredFraction(s), before.uncoveredFraction(s));
  }
}

TEST(CorrespondenceError, CoverageCountsGroundTruthFarFromEveryParticle) {
  // Circles; on shape 1 the particles cover only the upper half. Uncovered: ground-truth points
  // farther than 2 mean spacings (of that shape's particles) from every particle.
  const int n = 200, m = 40;
  const auto gtAngles = uniformAngles(n);
  std::vector<PointMatrix> p, g;
  for (int s = 0; s < 3; ++s) {
    g.push_back(ellipse(gtAngles, 10, 10));
    std::vector<double> t(m);
    for (int i = 0; i < m; ++i) t[std::size_t(i)] = (s == 1 ? kPi : 2 * kPi) * (i + 0.5) / m;
    p.push_back(ellipse(t, 10, 10));
  }
  const auto r = computeCorrespondenceError(p, g);
  EXPECT_EQ(r.uncoveredFraction(0), 0.0);
  EXPECT_EQ(r.uncoveredFraction(2), 0.0);
  // Shape 1: spacing = chord of pi/40; a ground-truth point at angle a in the lower half is
  // uncovered when its distance to the nearest end particle exceeds 2 spacings.
  const double h = 2 * 10 * std::sin(kPi / m / 2);
  const double t0 = kPi * 0.5 / m, t1 = kPi * (m - 0.5) / m;
  int uncovered = 0;
  for (double a : gtAngles) {
    if (a <= t1 && a >= t0) continue;
    const double d0 = 2 * 10 * std::sin(std::min(std::abs(a - t0), 2 * kPi - std::abs(a - t0)) / 2);
    const double d1 = 2 * 10 * std::sin(std::abs(a - t1) / 2);
    if (std::min(d0, d1) > 2 * h) ++uncovered;
  }
  EXPECT_GT(uncovered, 80);
  EXPECT_NEAR(r.shapeSpacing(1), h, 1e-9);
  EXPECT_DOUBLE_EQ(r.uncoveredFraction(1), double(uncovered) / n);
  EXPECT_NEAR(r.largestGap(1), 10 * 2 * std::sin((kPi / 2 + t0) / 2) / h, 0.05 * 10 / h);
}

TEST(CorrespondenceError, InconsistentInputIsRejectedNamingTheShape) {
  std::vector<PointMatrix> p, g;
  irregularCohort(p, g);
  auto g2 = g;
  g2[3] = g[3].topRows(90);
  try {
    computeCorrespondenceError(p, g2);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "correspondence error: shape 4 has 90 x 2 ground-truth points, shape 1 has 96 x 2");
  }
  EXPECT_THROW(computeCorrespondenceError({p[0]}, {g[0]}), std::exception);
  EXPECT_THROW(computeCorrespondenceError(p, {g[0], g[1]}), std::exception);
}
