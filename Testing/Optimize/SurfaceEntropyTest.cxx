// Surface entropy: finite-difference gradient checks and the Parzen sigma known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "GeodesicSphereDomain.h"
#include "pssm/Optimize/SurfaceEntropy.h"

using namespace pssm;

namespace {
template <unsigned D>
std::vector<SamplingNeighbor<D>> randomNeighbors(int n, std::mt19937_64& rng, bool weighted) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<SamplingNeighbor<D>> out;
  for (int j = 0; j < n; ++j) {
    SamplingNeighbor<D> nb;
    for (unsigned k = 0; k < D; ++k) nb.position[k] = 1.5 * u(rng);
    nb.weight = weighted ? 0.5 + 0.5 * std::abs(u(rng)) : 1.0;
    nb.kappa = weighted ? 1.0 + std::abs(u(rng)) : 1.0;
    nb.index = j;
    out.push_back(nb);
  }
  return out;
}

template <unsigned D>
void checkGradient(bool weighted) {
  std::mt19937_64 rng(7);
  SurfaceEntropy<D> term;
  for (int trial = 0; trial < 20; ++trial) {
    auto nbs = randomNeighbors<D>(8, rng, weighted);
    PointD<D> x = PointD<D>::Constant(0.1 * trial / 20.0);
    const double sigma = 0.4 + 0.05 * trial;
    const auto ev = term.evaluate(x, nbs, sigma);
    EXPECT_NEAR(ev.energy, term.energy(x, nbs, sigma), 1e-14);
    for (unsigned k = 0; k < D; ++k) {
      const double h = 1e-6;
      PointD<D> xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const double fd = (term.energy(xp, nbs, sigma) - term.energy(xm, nbs, sigma)) / (2 * h);
      EXPECT_NEAR(ev.gradient[k], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "trial " << trial << " k " << k;
    }
  }
}
}  // namespace

TEST(SurfaceEntropy, GradientMatchesFiniteDifferences3D) { checkGradient<3>(false); }
TEST(SurfaceEntropy, GradientMatchesFiniteDifferencesWeightedCurvature3D) { checkGradient<3>(true); }
TEST(SurfaceEntropy, GradientMatchesFiniteDifferences2D) { checkGradient<2>(true); }

TEST(SurfaceEntropy, GradientRepels) {
  // descending the energy moves a particle away from a single neighbour
  SurfaceEntropy<3> term;
  std::vector<SamplingNeighbor<3>> nbs(1);
  nbs[0].position = PointD<3>(1, 0, 0);
  const auto ev = term.evaluate(PointD<3>::Zero(), nbs, 1.0);
  EXPECT_GT(ev.gradient[0], 0.0);  // x - g moves toward -x, away from the neighbour
  EXPECT_NEAR(ev.maxStep, 0.1, 1e-15);
}

TEST(SurfaceEntropy, SigmaOfOneNeighbourIsDistanceOverSqrtM) {
  // L(s) = -d^2/(2 s^2) - M log s is maximal at s = d / sqrt(M)
  for (double d : {0.5, 2.0, 7.0}) {
    SurfaceEntropy<3> term;
    std::vector<SamplingNeighbor<3>> nbs(1);
    nbs[0].position = PointD<3>(d, 0, 0);
    EXPECT_NEAR(term.estimateSigma(PointD<3>::Zero(), nbs, 0.1 * d), d / std::sqrt(3.0), 1e-6 * d);
    EXPECT_NEAR(term.estimateSigma(PointD<3>::Zero(), nbs, 10 * d), d / std::sqrt(3.0), 1e-6 * d);
  }
}

TEST(SurfaceEntropy, SigmaMaximisesTheLocalLikelihood) {
  std::mt19937_64 rng(3);
  SurfaceEntropy<3> term;
  auto nbs = randomNeighbors<3>(12, rng, true);
  const PointD<3> x = PointD<3>::Zero();
  const double s = term.estimateSigma(x, nbs, 0.3);
  auto L = [&](double sg) {
    double a = 0;
    for (const auto& nb : nbs) {
      const double d = nb.kappa * (x - nb.position).norm();
      a += nb.weight * std::exp(-d * d / (2 * sg * sg));
    }
    return std::log(a) - 3 * std::log(sg);
  };
  EXPECT_GT(L(s), L(s * 1.01));
  EXPECT_GT(L(s), L(s * 0.99));
}

TEST(SurfaceEntropy, NoNeighboursKeepsSigmaAndZeroGradient) {
  SurfaceEntropy<3> term;
  std::vector<SamplingNeighbor<3>> none;
  EXPECT_DOUBLE_EQ(term.estimateSigma(PointD<3>::Zero(), none, 2.5), 2.5);
  const auto ev = term.evaluate(PointD<3>::Zero(), none, 1.0);
  EXPECT_EQ(ev.gradient.norm(), 0.0);
  EXPECT_TRUE(std::isfinite(ev.energy));
}

TEST(SurfaceEntropy, CurvatureScaleIsClampedToOneAndOnePlusRho) {
  EXPECT_DOUBLE_EQ(curvatureScale(0.5, 0.0, 0.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(curvatureScale(0.5, 2.0, 0.0, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(curvatureScale(-3.0, 2.0, 0.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(curvatureScale(9.0, 2.0, 0.0, 1.0), 3.0);
  EXPECT_DOUBLE_EQ(curvatureScale(9.0, 2.0, 1.0, 1.0), 1.0);
}

// A domain with its own distance: the entropy's pair offsets are the domain's, |o| = d, and the
// gradient is the derivative of the energy in that distance (finite differences).
TEST(SurfaceEntropy, GeodesicDomainDistanceGivesItsGradient) {
  const test::GeodesicSphereDomain sphere(2.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PointD<3> x = sphere.project(PointD<3>(1.0, 0.4, 0.3));
  std::vector<SamplingNeighbor<3>> nbs;
  for (int j = 0; j < 6; ++j) {
    SamplingNeighbor<3> nb;
    nb.position = sphere.project(x + 0.8 * PointD<3>(u(rng), u(rng), u(rng)));
    nb.index = j;
    nbs.push_back(nb);
  }
  SurfaceEntropy<3> plain, geodesic({}, &sphere);
  for (const auto& nb : nbs) {
    EXPECT_NEAR(geodesic.offset(x, nb).norm(), sphere.distance(x, nb.position), 1e-12);
    EXPECT_GT(sphere.distance(x, nb.position), (x - nb.position).norm());  // longer than the chord
  }
  const double sigma = 0.5;
  const auto ev = geodesic.evaluate(x, nbs, sigma);
  EXPECT_GT(std::abs(ev.energy - plain.evaluate(x, nbs, sigma).energy), 1e-6);  // the distance matters
  const PointD<3> n = sphere.normal(x);
  for (const PointD<3>& dir : {PointD<3>(n.cross(PointD<3>::UnitZ()).normalized()),
                               PointD<3>(n.cross(n.cross(PointD<3>::UnitZ())).normalized())}) {
    const double h = 1e-6;
    const double fd = (geodesic.energy(x + h * dir, nbs, sigma) - geodesic.energy(x - h * dir, nbs, sigma)) / (2 * h);
    EXPECT_NEAR(ev.gradient.dot(dir), fd, 1e-6 * std::max(1.0, std::abs(fd)));
  }
  // virtual particles (index -1) keep Euclidean offsets
  SamplingNeighbor<3> virt = nbs.front();
  virt.index = -1;
  EXPECT_NEAR((geodesic.offset(x, virt) - (x - virt.position)).norm(), 0.0, 1e-15);
}
