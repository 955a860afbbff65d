#include "pssm/Statistics/Regression.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

void checkRegressionInput(const Matrix& Y, const Vector& t) {
  if (Y.cols() != t.size())
    throw InvalidArgument("shapeRegression: " + std::to_string(t.size()) + " values of the explanatory variable for " +
                          std::to_string(Y.cols()) + " shapes");
  if (Y.cols() < 3) throw InvalidArgument("shapeRegression: need at least 3 shapes");
  if (!Y.allFinite() || !t.allFinite()) throw InvalidArgument("shapeRegression: non-finite input");
  if (!((t.array() - t.mean()).square().sum() > 0))
    throw InvalidArgument("shapeRegression: the explanatory variable is constant");
}

// Centred sufficient statistics: slope = Yc tc / (tc . tc).
struct Fit {
  Vector mean, slope;
  double ssTot = 0, ssErr = 0;
};

Fit fit(const Matrix& Y, const Vector& t) {
  Fit f;
  f.mean = Y.rowwise().mean();
  const Matrix Yc = Y.colwise() - f.mean;
  const Vector tc = t.array() - t.mean();
  f.slope = Yc * tc / tc.squaredNorm();
  f.ssTot = Yc.squaredNorm();
  f.ssErr = (Yc - f.slope * tc.transpose()).squaredNorm();
  return f;
}

double rSquaredOf(const Fit& f) { return f.ssTot > 0 ? std::clamp(1.0 - f.ssErr / f.ssTot, 0.0, 1.0) : 0.0; }

}  // namespace

double regressionRSquared(const Matrix& Y, const Vector& t) {
  checkRegressionInput(Y, t);
  return rSquaredOf(fit(Y, t));
}

RegressionResult shapeRegression(const Matrix& Y, const Vector& t, const PermutationOptions& options) {
  checkRegressionInput(Y, t);
  if (options.permutations < 0) throw InvalidArgument("shapeRegression: permutations must be >= 0");
  const Fit f = fit(Y, t);
  RegressionResult r;
  r.slope = f.slope;
  r.intercept = f.mean - f.slope * t.mean();
  r.rSquared = rSquaredOf(f);
  const double n = double(Y.cols());
  r.fStatistic = r.rSquared >= 1.0 ? 1e300 : r.rSquared / ((1.0 - r.rSquared) / (n - 2.0));
  r.permutations = options.permutations;
  if (options.permutations == 0) return r;

  // Permute t through the shared label shuffler (a permutation of the indices 0..n-1).
  std::vector<int> index(std::size_t(Y.cols()));
  std::iota(index.begin(), index.end(), 0);
  std::vector<char> exceeds(std::size_t(options.permutations), 0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < options.permutations; ++k) {
    const std::vector<int> perm = permutedLabels(index, options.seed, k);
    Vector tk(t.size());
    for (Eigen::Index i = 0; i < t.size(); ++i) tk(i) = t(perm[std::size_t(i)]);
    exceeds[std::size_t(k)] = rSquaredOf(fit(Y, tk)) >= r.rSquared * (1.0 - 1e-10);
  }
  int B = 0;
  for (char e : exceeds) B += e;
  r.permutationPValue = permutationPValue(B, options.permutations);
  return r;
}

}  // namespace pssm
