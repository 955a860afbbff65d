#include "ReportTestData.h"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

namespace pssm::reporttest {

PointMatrix fibonacciSphere(int m) {
  PointMatrix p(m, 3);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < m; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / m, r = std::sqrt(1.0 - z * z), t = golden * i;
    p.row(i) << r * std::cos(t), r * std::sin(t), z;
  }
  return p;
}

AnalysisResults syntheticEllipsoidResults(int n, int m, bool groups) {
  AnalysisResults r;
  r.dims = 3;
  r.particles = m;
  r.particlesPerDomain = {m};
  r.shapes.resize(3 * m, n);
  const PointMatrix u = fibonacciSphere(m);
  std::mt19937_64 rng(7);
  auto uniform = [&] { return double(rng() >> 11) * (1.0 / 9007199254740992.0) - 0.5; };
  for (int s = 0; s < n; ++s) {
    const bool patient = groups && s % 2 == 1;
    const double a = 20 + 4 * uniform(), b = 15 + 2.5 * uniform() + (patient ? 1.5 : 0.0), c = 10 + 1.0 * uniform();
    r.subjectNames.push_back("subject" + std::to_string(s));
    r.subjectFiles.push_back("subject" + std::to_string(s) + "_world.particles");
    if (groups) r.groupLabels.push_back(patient ? "patient" : "control");
    for (int j = 0; j < m; ++j) {
      r.shapes(3 * j, s) = a * u(j, 0);
      r.shapes(3 * j + 1, s) = b * u(j, 1);
      r.shapes(3 * j + 2, s) = c * u(j, 2);
    }
  }
  if (groups) r.groupNames = {"control", "patient"};
  r.mean = r.shapes.rowwise().mean();
  const Matrix centred = r.shapes.colwise() - r.mean;
  Eigen::SelfAdjointEigenSolver<Matrix> es(centred.transpose() * centred / double(n - 1));
  int K = 0;
  for (int k = n - 1; k >= 0; --k)
    if (es.eigenvalues()(k) > 1e-10 * es.eigenvalues()(n - 1)) ++K;
  r.eigenvalues.resize(K);
  r.modes.resize(3 * m, K);
  for (int k = 0; k < K; ++k) {
    const int i = n - 1 - k;
    r.eigenvalues(k) = es.eigenvalues()(i);
    r.modes.col(k) = (centred * es.eigenvectors().col(i)).normalized();
  }
  r.explainedVariance = r.eigenvalues / r.eigenvalues.sum();
  r.cumulativeVariance.resize(K);
  double acc = 0;
  for (int k = 0; k < K; ++k) r.cumulativeVariance(k) = (acc += r.explainedVariance(k));
  r.scores = centred.transpose() * r.modes;
  r.modeSigmas = {-2, -1, 1, 2};
  r.meanNormals.resize(m, 3);
  for (int j = 0; j < m; ++j) {  // ellipsoid normal ~ gradient of x^2/a^2 + ...
    const Eigen::Vector3d p(r.mean(3 * j), r.mean(3 * j + 1), r.mean(3 * j + 2));
    r.meanNormals.row(j) = Eigen::Vector3d(p.x() / 400, p.y() / 225, p.z() / 100).normalized().transpose();
  }
  for (EvaluationCurves* e : {&r.evaluationReference, &r.evaluationStandard}) {
    e->definition = e == &r.evaluationReference ? "reference" : "standard";
    const int k = n - 1;
    e->compactness = e->compactnessSe = e->generalization = e->generalizationSe = e->specificity = e->specificitySe =
        Vector::Zero(k);
    for (int i = 0; i < k; ++i) {
      e->modes.push_back(i + 1);
      e->compactness(i) = i < K ? r.cumulativeVariance(i) : 1.0;
      e->compactnessSe(i) = 0.01;
      e->generalization(i) = 2.0 / (i + 1);
      e->generalizationSe(i) = 0.1 / (i + 1);
      e->specificity(i) = 1.0 + 0.1 * i;
      e->specificitySe(i) = 0.05;
    }
  }
  r.parallelAnalysisModes = 2;
  r.parallelAnalysisThreshold = Vector::Constant(K, 0.5 * r.eigenvalues(std::min(K - 1, 1)));
  if (groups) {
    r.pairCorrection = "none";
    GroupComparison g;
    g.groupA = "control";
    g.groupB = "patient";
    Vector sa = Vector::Zero(3 * m), sb = Vector::Zero(3 * m);
    for (int s = 0; s < n; ++s) (r.groupLabels[s] == "patient" ? sb : sa) += r.shapes.col(s);
    g.countA = (n + 1) / 2;
    g.countB = n / 2;
    g.meanA = sa / g.countA;
    g.meanB = sb / g.countB;
    g.meanDifference = r.toPoints(g.meanB - g.meanA);
    g.differenceMagnitude = g.meanDifference.rowwise().norm();
    g.normalDisplacement = (g.meanDifference.array() * r.meanNormals.array()).rowwise().sum();
    g.particleT2 = g.differenceMagnitude * 3.0;
    g.particlePValues = (-g.differenceMagnitude.array()).exp().matrix();
    g.particlePValuesFdr = (g.particlePValues * 1.5).cwiseMin(1.0);
    g.modesUsed = 2;
    g.hotellingT2 = 14.2;
    g.fStatistic = 6.31;
    g.fDf1 = 2;
    g.fDf2 = n - 3;
    g.fPValue = 0.019;
    g.permutationPValue = 0.021;
    g.permutations = 999;
    g.permutationPValueAdjusted = 0.021;
    g.ldaDisplacement = g.meanDifference / g.meanDifference.norm();
    g.ldaDirection = (g.meanB - g.meanA).normalized();
    r.groupComparisons.push_back(g);
  }
  return r;
}

}  // namespace pssm::reporttest
