#pragma once
// Regression of the leading PCA mode scores of a shape matrix on one explanatory variable: the
// statistic of dissertation Ch. 3's permutation tests ("we compute the test statistics using the
// two dominant modes from a PCA on the set of correspondences"), eq. 6 and 7.
//
// Y is D x n (one column per shape), t has n values. The scores s_n (M values per shape) are the
// projections of the centred shapes on the leading M = min(modes, rank) principal modes
// (PCA.h). Each score column k is fitted by least squares, s_nk ~ a_k + b_k t_n, and
//   R^2 = 1 - sum_k SS_err,k / sum_k SS_tot,k   (eq. 7, summed over the M score columns),
//   F   = (R^2 / (m - 1)) / ((1 - R^2) / (n - m))   with m = 2 parameters (eq. 6),
//   p   = P(F(m - 1, n - m) >= F)   (the parametric p-value, Distributions.h).
// R^2 is invariant to any rotation and translation applied to every shape alike (the scores
// change only by sign). The permutation test permutes t against the fixed scores with
// permutedLabels (Hotelling.h), so permutation k is a pure function of (seed, k).
#include "pssm/Common/Types.h"
#include "pssm/Statistics/Hotelling.h"

namespace pssm {

struct ModeRegressionResult {
  int modes = 0;           ///< M used: min(requested, number of non-degenerate PCA modes)
  double rSquared = 0;     ///< in [0, 1]
  double fStatistic = 0;   ///< 0 when R^2 = 0; 1e300 when R^2 = 1 (no residual)
  double pParametric = 1;  ///< fDistributionUpperTail(F, 1, n - 2)
  Matrix scores;           ///< n x modes: PCA scores of the shapes (centred; PCA.h's sign convention)
  Vector intercept;        ///< modes: a_k of s_k ~ a_k + b_k t
  Vector slope;            ///< modes: b_k
};

/// InvalidArgument for: t.size() != Y.cols(), n < 3, modes < 1, non-finite Y or t, constant t,
/// all shapes identical (no mode).
ModeRegressionResult modeRegression(const Matrix& Y, const Vector& t, int modes);

/// The F statistic of modeRegression (the permutation-test statistic); same checks.
double modeRegressionF(const Matrix& Y, const Vector& t, int modes);

/// F of the regression of given scores (n x M, any M >= 1) on t: the statistic for one permuted t.
double scoreRegressionF(const Matrix& scores, const Vector& t);

struct ModePermutationTest {
  double pValue = 1;   ///< (B + 1) / (P + 1)
  int permutations = 0;  ///< P
  int exceed = 0;        ///< B: permuted F >= observed F (relative tolerance 1e-10)
  double nullMin = 0, nullMax = 0;  ///< smallest and largest permuted F
};

/// Permutation test of `fit` (from modeRegression(Y, t, ...)): permutation k (0-based) evaluates
/// the scores against t permuted by permutedLabels(0..n-1, seed, k). Any thread count gives the
/// same result. InvalidArgument for options.permutations < 1 or a t of the wrong length.
ModePermutationTest modeRegressionPermutationTest(const ModeRegressionResult& fit, const Vector& t,
                                                  const PermutationOptions& options);

}  // namespace pssm
