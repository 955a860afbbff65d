#pragma once
// Two-sample Hotelling T^2: parametric F test, permutation test and the linear discriminant.
//
// Data are p x n matrices with one observation per column (PCA scores transposed, or the
// coordinates of one particle); `group` holds n labels, 0 for group A and 1 for group B.
//   W   = (S_A + S_B) / (nA + nB - 2)        pooled covariance (S_g the scatter about the group mean)
//   T^2 = nA nB / (nA + nB) d^T W^-1 d,      d = mean_B - mean_A
//   F   = (nA + nB - p - 1) / (p (nA + nB - 2)) T^2  ~  F(p, nA + nB - p - 1) under equal means.
// W^-1 is the pseudo-inverse (eigenvalues below 1e-12 of the largest are treated as zero), so a
// rank-deficient W gives a finite statistic; with W = 0 the statistic is 0 (documented
// degenerate case: no within-group spread).
#include <cstdint>
#include <vector>

#include "pssm/Common/Types.h"

namespace pssm {

struct HotellingResult {
  int nA = 0, nB = 0;
  double t2 = 0;
  double f = 0;
  int df1 = 0, df2 = 0;
  double pValue = 1;  ///< P(F(df1, df2) >= f)
};

/// T^2 only. Throws InvalidArgument unless group has X.cols() entries, each 0 or 1, each group
/// has >= 1 member and n = nA + nB >= 3, and X is finite.
double hotellingT2(const Matrix& X, const std::vector<int>& group);

/// T^2 with its F p-value. Needs nA, nB >= 2 and p <= nA + nB - 2 (so that df2 >= 1);
/// InvalidArgument otherwise.
HotellingResult hotellingTwoSample(const Matrix& X, const std::vector<int>& group);

struct PermutationOptions {
  int permutations = 1000;  ///< P, >= 1
  std::uint64_t seed = 1;   ///< permutation k uses Random(deriveSeed(seed, k))
};

/// The labels of permutation k (0-based) of `group`: a Fisher-Yates shuffle of it with
/// Random(deriveSeed(seed, k)). Every test below permutes labels with this function.
std::vector<int> permutedLabels(const std::vector<int>& group, std::uint64_t seed, int k);

/// (B + 1) / (P + 1): B = number of the P permuted statistics >= the observed one.
double permutationPValue(int exceed, int permutations);

/// Permutation p-value of T^2: labels permuted P times (permutedLabels), B counts permuted
/// statistics >= the observed one (relative tolerance 1e-10 for rounding). Internally the data
/// are whitened once by the total scatter S_T (invariant under permutation), for which
/// T^2 = c (n-2) q / (1 - c q), q = d^T S_T^+ d, c = nA nB / n: ranking by q is ranking by T^2.
double hotellingPermutationPValue(const Matrix& X, const std::vector<int>& group,
                                  const PermutationOptions& options);

/// Fisher's linear discriminant direction W^+ d in the space of X (length p), unit length,
/// pointing from group A towards group B (d^T w >= 0). Zero vector when d = 0.
Vector ldaDirection(const Matrix& X, const std::vector<int>& group);

/// Permutation machinery shared with the per-particle test: one variable block whitened by its
/// total scatter, so a permuted statistic costs O(rank * nB).
class WhitenedBlock {
public:
  /// X: p x n observations (columns).
  explicit WhitenedBlock(const Matrix& X);
  /// q = d^T S_T^+ d for the labelling `group` (0/1 entries).
  double q(const std::vector<int>& group) const;
  int rank() const { return int(Z_.rows()); }

private:
  Matrix Z_;  ///< rank x n whitened, centred data
};

}  // namespace pssm
