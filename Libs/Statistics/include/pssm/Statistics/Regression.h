#pragma once
// Ordinary least-squares shape regression y_n = a + b t_n + e_n for every coordinate of the shape
// vectors at once (dissertation Chapter 3), with the goodness of fit and a permutation test of
// the explanatory variable.
//   R^2 = 1 - SS_err / SS_tot, both summed over all coordinates;
//   F   = R^2 / ((1 - R^2) / (n - 2))  (dissertation eq. 6 with m = 2 parameters);
//   p   = (B + 1) / (P + 1) with B the permutations of t whose R^2 >= the observed one.
#include "pssm/Common/Types.h"
#include "pssm/Statistics/Hotelling.h"

namespace pssm {

struct RegressionResult {
  Vector intercept;  ///< D: a (shape at t = 0)
  Vector slope;      ///< D: b (shape change per unit t)
  double rSquared = 0;
  double fStatistic = 0;  ///< 0 when R^2 = 0; capped at 1e300 when R^2 = 1
  double permutationPValue = 1;
  int permutations = 0;
};

/// Y: D x n (n >= 3), t: n values with non-zero spread. options.permutations = 0 skips the test
/// (p-value 1). InvalidArgument for mismatched sizes, constant t or non-finite input.
RegressionResult shapeRegression(const Matrix& Y, const Vector& t, const PermutationOptions& options);

/// R^2 of the fit of Y on t (the permutation statistic).
double regressionRSquared(const Matrix& Y, const Vector& t);

}  // namespace pssm
