#include "pssm/Statistics/ModeRegression.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/Distributions.h"
#include "pssm/Statistics/PCA.h"

namespace pssm {
namespace {

void checkT(const Vector& t, Eigen::Index n, const char* who) {
  const std::string w(who);
  if (t.size() != n)
    throw InvalidArgument(w + ": " + std::to_string(t.size()) + " values of the explanatory variable for " +
                          std::to_string(n) + " shapes");
  if (n < 3) throw InvalidArgument(w + ": need at least 3 shapes, got " + std::to_string(n));
  if (!t.allFinite()) throw InvalidArgument(w + ": the explanatory variable has a non-finite value");
  const double spread = t.maxCoeff() - t.minCoeff();
  if (!(spread > 1e-12 * t.cwiseAbs().maxCoeff())) {
    std::ostringstream v;
    v.precision(17);
    v << t(0);
    throw InvalidArgument(w + ": the explanatory variable is constant (all " + std::to_string(n) + " values are " +
                          v.str() + "); the slope is not identifiable");
  }
}

struct ScoreFit {
  Vector intercept, slope;
  double rSquared = 0;
};

ScoreFit fitScores(const Matrix& S, const Vector& t) {
  const Vector tc = t.array() - t.mean();
  const Eigen::RowVectorXd mean = S.colwise().mean();
  const Matrix Sc = S.rowwise() - mean;
  ScoreFit f;
  f.slope = Sc.transpose() * tc / tc.squaredNorm();
  f.intercept = mean.transpose() - f.slope * t.mean();
  const double ssTot = Sc.squaredNorm();
  const double ssErr = (Sc - tc * f.slope.transpose()).squaredNorm();
  f.rSquared = ssTot > 0 ? std::clamp(1.0 - ssErr / ssTot, 0.0, 1.0) : 0.0;
  return f;
}

double fOf(double r2, double n) { return r2 >= 1.0 ? 1e300 : r2 / ((1.0 - r2) / (n - 2.0)); }

}  // namespace

ModeRegressionResult modeRegression(const Matrix& Y, const Vector& t, int modes) {
  checkT(t, Y.cols(), "modeRegression");
  if (modes < 1) throw InvalidArgument("modeRegression: modes must be >= 1, got " + std::to_string(modes));
  if (!Y.allFinite()) throw InvalidArgument("modeRegression: the shape matrix has a non-finite entry");
  PcaOptions po;
  po.maxModes = modes;
  const PcaResult pca = computePca(Y, po);
  if (pca.eigenvalues.size() == 0)
    throw InvalidArgument("modeRegression: all " + std::to_string(Y.cols()) + " shapes are identical (no PCA mode)");
  ModeRegressionResult r;
  r.modes = int(pca.eigenvalues.size());
  r.scores = pca.scores;
  const ScoreFit f = fitScores(r.scores, t);
  r.intercept = f.intercept;
  r.slope = f.slope;
  r.rSquared = f.rSquared;
  const double n = double(Y.cols());
  r.fStatistic = fOf(r.rSquared, n);
  r.pParametric = fDistributionUpperTail(r.fStatistic, 1.0, n - 2.0);
  return r;
}

double modeRegressionF(const Matrix& Y, const Vector& t, int modes) { return modeRegression(Y, t, modes).fStatistic; }

double scoreRegressionF(const Matrix& scores, const Vector& t) {
  checkT(t, scores.rows(), "scoreRegressionF");
  if (scores.cols() < 1 || !scores.allFinite())
    throw InvalidArgument("scoreRegressionF: need at least one finite score column");
  return fOf(fitScores(scores, t).rSquared, double(scores.rows()));
}

ModePermutationTest modeRegressionPermutationTest(const ModeRegressionResult& fit, const Vector& t,
                                                  const PermutationOptions& options) {
  checkT(t, fit.scores.rows(), "modeRegressionPermutationTest");
  if (options.permutations < 1)
    throw InvalidArgument("modeRegressionPermutationTest: permutations must be >= 1, got " +
                          std::to_string(options.permutations));
  const Eigen::Index n = t.size();
  std::vector<int> index(static_cast<std::size_t>(n));
  std::iota(index.begin(), index.end(), 0);
  std::vector<double> nullF(std::size_t(options.permutations));
#pragma omp parallel for schedule(static)
  for (int k = 0; k < options.permutations; ++k) {
    const std::vector<int> perm = permutedLabels(index, options.seed, k);
    Vector tk(n);
    for (Eigen::Index i = 0; i < n; ++i) tk(i) = t(perm[std::size_t(i)]);
    nullF[std::size_t(k)] = fOf(fitScores(fit.scores, tk).rSquared, double(n));
  }
  ModePermutationTest out;
  out.permutations = options.permutations;
  out.nullMin = *std::min_element(nullF.begin(), nullF.end());
  out.nullMax = *std::max_element(nullF.begin(), nullF.end());
  for (double f : nullF) out.exceed += f >= fit.fStatistic * (1.0 - 1e-10);
  out.pValue = permutationPValue(out.exceed, out.permutations);
  return out;
}

}  // namespace pssm
