// coverageOf (pssm/Optimize/Coverage.h, issue 9): gap = largest distance from a surface sample to
// its nearest particle, spacing = mean nearest-neighbour distance, coverage = gap / spacing.
//
// Analytic values used below (circle of radius R, chord distances, as coverageOf is Euclidean):
//  * N particles evenly spaced (angle 2 pi / N apart): every particle's nearest neighbour is at the
//    chord 2 R sin(pi / N); the sample farthest from any particle is an arc midpoint, pi / N away
//    in angle from its two nearest particles, i.e. at the chord 2 R sin(pi / (2N)). Hence
//        coverage = sin(pi / (2N)) / sin(pi / N)   ( = 1 / (2 cos(pi / (2N))) ).
//  * m particles at angles 0, d, ..., (m-1) d (d < pi) leaving a particle-free arc of angle
//    phi = 2 pi - (m-1) d > d (arc length L = R phi): spacing = 2 R sin(d / 2) (the end particles
//    too have a neighbour d away), gap = 2 R sin(phi / 4) = 2 R sin(L / (4R)) (the midpoint of the
//    free arc), coverage = sin(phi / 4) / sin(d / 2).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "pssm/Common/Types.h"
#include "pssm/Optimize/Coverage.h"

using namespace pssm;

namespace {
constexpr double kPi = 3.14159265358979323846;

PositionsD<2> circleParticles(const std::vector<double>& angles, double R) {
  PositionsD<2> P(Eigen::Index(angles.size()), 2);
  for (std::size_t k = 0; k < angles.size(); ++k) P.row(Eigen::Index(k)) << R * std::cos(angles[k]), R * std::sin(angles[k]);
  return P;
}

std::vector<PointD<2>> circleSamples(int m, double R, double offset = 0) {
  std::vector<PointD<2>> S;
  for (int k = 0; k < m; ++k) {
    const double a = offset + 2 * kPi * k / m;
    S.emplace_back(R * std::cos(a), R * std::sin(a));
  }
  return S;
}

std::vector<double> evenAngles(int n, double offset = 0) {
  std::vector<double> a;
  for (int k = 0; k < n; ++k) a.push_back(offset + 2 * kPi * k / n);
  return a;
}

/// Fibonacci lattice of n points on the unit sphere.
std::vector<PointD<3>> fibonacciSphere(int n) {
  std::vector<PointD<3>> out;
  const double golden = kPi * (1 + std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = golden * (i + 0.5);
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

template <unsigned D>
PositionsD<D> toRows(const std::vector<PointD<D>>& pts) {
  PositionsD<D> P(Eigen::Index(pts.size()), int(D));
  for (std::size_t k = 0; k < pts.size(); ++k) P.row(Eigen::Index(k)) = pts[k].transpose();
  return P;
}

/// O(n m) reference implementation of the definition.
template <unsigned D>
DomainCoverage bruteForce(const PositionsD<D>& P, const std::vector<PointD<D>>& S) {
  DomainCoverage c;
  double sum = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < P.rows(); ++j)
      if (j != i) best = std::min(best, (P.row(i) - P.row(j)).norm());
    sum += best;
  }
  c.spacing = sum / double(P.rows());
  for (const auto& q : S) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < P.rows(); ++j) best = std::min(best, (P.row(j).transpose() - q).norm());
    c.gap = std::max(c.gap, best);
  }
  c.coverage = c.gap / c.spacing;
  return c;
}

template <unsigned D>
PositionsD<D> transformRows(const PositionsD<D>& P, const MatrixD<D>& A, const PointD<D>& t) {
  PositionsD<D> Q(P.rows(), int(D));
  for (Eigen::Index i = 0; i < P.rows(); ++i) Q.row(i) = (A * P.row(i).transpose() + t).transpose();
  return Q;
}

template <unsigned D>
std::vector<PointD<D>> transformPoints(const std::vector<PointD<D>>& S, const MatrixD<D>& A, const PointD<D>& t) {
  std::vector<PointD<D>> out;
  for (const auto& q : S) out.push_back(A * q + t);
  return out;
}
}  // namespace

TEST(Coverage, EvenlySpacedCircleMatchesTheChordFormula) {
  const double R = 10;
  for (int N : {3, 8, 12, 40, 64}) {
    const PositionsD<2> P = circleParticles(evenAngles(N, 0.3), R);
    // dense samples not aligned with the arc midpoints: the discretization error of the gap is
    // at most half a sample step (pi R / 100000 ~ 3e-4 R) times the slope there (<= R)
    const auto S = circleSamples(100000, R, 0.123);
    const DomainCoverage c = coverageOf<2>(P, S);
    const double expected = std::sin(kPi / (2 * N)) / std::sin(kPi / N);
    EXPECT_EQ(c.samples, S.size());
    EXPECT_NEAR(c.spacing, 2 * R * std::sin(kPi / N), 1e-9 * R) << N;
    EXPECT_NEAR(c.gap, 2 * R * std::sin(kPi / (2 * N)), 1e-3 * c.spacing) << N;
    EXPECT_NEAR(c.coverage, expected, 1e-3) << N;
  }
}

TEST(Coverage, ParticleFreeArcGivesTheAnalyticGap) {
  const double R = 5, d = 2 * kPi / 48;
  for (int m : {36, 24, 10}) {
    std::vector<double> angles;
    for (int k = 0; k < m; ++k) angles.push_back(0.7 + k * d);
    const double phi = 2 * kPi - (m - 1) * d;  // the free arc: L = R phi
    const DomainCoverage c = coverageOf<2>(circleParticles(angles, R), circleSamples(48000, R, 0.01));
    EXPECT_NEAR(c.spacing, 2 * R * std::sin(d / 2), 1e-9 * R) << m;
    EXPECT_NEAR(c.gap, 2 * R * std::sin(phi / 4), 1e-3 * R) << m;
    EXPECT_NEAR(c.coverage, std::sin(phi / 4) / std::sin(d / 2), 2e-3) << m;
    // an uncovered arc must read as far worse than an even spread (about L / (2 spacing))
    EXPECT_GT(c.coverage, 2.5) << m;
  }
}

TEST(Coverage, InvariantToScalingAndRigidMotion) {
  std::vector<double> angles;  // irregular: a free arc and uneven spacing
  for (int k = 0; k < 30; ++k) angles.push_back(0.2 + 0.17 * k + 0.03 * std::sin(3.0 * k));
  const PositionsD<2> P = circleParticles(angles, 7);
  const auto S = circleSamples(20000, 7);
  const DomainCoverage c = coverageOf<2>(P, S);
  ASSERT_GT(c.coverage, 0);

  const DomainCoverage scaled = coverageOf<2>(4.0 * P, transformPoints<2>(S, 4.0 * MatrixD<2>::Identity(), PointD<2>::Zero()));
  EXPECT_NEAR(scaled.coverage, c.coverage, 1e-12 * c.coverage);
  EXPECT_NEAR(scaled.gap, 4 * c.gap, 1e-12 * c.gap);
  EXPECT_NEAR(scaled.spacing, 4 * c.spacing, 1e-12 * c.spacing);

  const double a = 2.4;  // > 90 degrees
  MatrixD<2> Rot;
  Rot << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const PointD<2> t(123.4, -56.7);
  const DomainCoverage moved = coverageOf<2>(transformRows<2>(P, Rot, t), transformPoints<2>(S, Rot, t));
  EXPECT_NEAR(moved.coverage, c.coverage, 1e-9 * c.coverage);
  EXPECT_NEAR(moved.gap, c.gap, 1e-9 * c.gap);

  // 3D: Fibonacci sphere with a removed cap, scaled by 4 and moved rigidly
  std::vector<PointD<3>> pts;
  for (const auto& p : fibonacciSphere(300))
    if (p.z() < 0.8) pts.push_back(p);
  const PositionsD<3> P3 = toRows<3>(pts);
  const auto S3 = fibonacciSphere(20000);
  const DomainCoverage c3 = coverageOf<3>(P3, S3);
  const MatrixD<3> R3 = Eigen::AngleAxisd(2.0, Vector3(1, 2, -0.5).normalized()).toRotationMatrix();
  const PointD<3> t3(40, -12, 7.5);
  const DomainCoverage m3 = coverageOf<3>(transformRows<3>(P3, 4.0 * R3, t3), transformPoints<3>(S3, 4.0 * R3, t3));
  EXPECT_NEAR(m3.coverage, c3.coverage, 1e-9 * c3.coverage);
  EXPECT_NEAR(m3.gap, 4 * c3.gap, 1e-9 * c3.gap);
}

TEST(Coverage, FewerThanTwoParticlesGiveZero) {
  const auto S = circleSamples(100, 1);
  for (int n : {0, 1}) {
    const DomainCoverage c = coverageOf<2>(circleParticles(evenAngles(n), 1), S);
    EXPECT_EQ(c.coverage, 0.0) << n;
    EXPECT_EQ(c.samples, S.size()) << n;
  }
  PositionsD<3> one(1, 3);
  one << 0, 0, 1;
  EXPECT_EQ(coverageOf<3>(one, fibonacciSphere(50)).coverage, 0.0);
  // and no samples: nothing to cover
  EXPECT_EQ(coverageOf<2>(circleParticles(evenAngles(8), 1), {}).coverage, 0.0);
}

TEST(Coverage, FibonacciSphereBoundsAndExactAgainstBruteForce) {
  const auto S = fibonacciSphere(12000);
  for (int N : {60, 200, 500}) {
    const PositionsD<3> P = toRows<3>(fibonacciSphere(N));
    const DomainCoverage c = coverageOf<3>(P, S);
    const DomainCoverage b = bruteForce<3>(P, S);
    // the grid search is exact
    EXPECT_NEAR(c.spacing, b.spacing, 1e-12) << N;
    EXPECT_NEAR(c.gap, b.gap, 1e-12) << N;
    // A near-uniform spread: a hexagonal lattice of spacing a has covering radius a / sqrt(3)
    // (coverage 0.577); the Fibonacci lattice is close to it. Any even spread is well below 1,
    // and the gap cannot be below the hexagonal optimum by more than the sphere's curvature and
    // the mean-vs-minimum spacing allow.
    std::cout << "[measure] Fibonacci sphere N=" << N << ": spacing " << c.spacing << ", gap " << c.gap
              << ", coverage " << c.coverage << "\n";
    EXPECT_GT(c.coverage, 0.5) << N;
    EXPECT_LT(c.coverage, 0.85) << N;
  }
  // a particle-free polar cap of angular radius theta: the pole is at least the chord
  // 2 sin(theta / 2) from every particle, and not much more (the lattice reaches the cap's rim)
  const double theta = 0.6;
  std::vector<PointD<3>> pts;
  for (const auto& p : fibonacciSphere(400))
    if (p.z() < std::cos(theta)) pts.push_back(p);
  const PositionsD<3> P = toRows<3>(pts);
  const DomainCoverage c = coverageOf<3>(P, S);
  const DomainCoverage b = bruteForce<3>(P, S);
  EXPECT_NEAR(c.gap, b.gap, 1e-12);
  EXPECT_GE(c.gap, 2 * std::sin(theta / 2) - 0.02);  // the sample nearest the pole is within 0.02 of it
  EXPECT_LE(c.gap, 2 * std::sin(theta / 2) + c.spacing);
  EXPECT_GT(c.coverage, 2 * std::sin(theta / 2) / c.spacing - 0.2);
}
