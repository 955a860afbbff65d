#include "pssm/Statistics/Hotelling.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/Distributions.h"
#include "pssm/Statistics/Random.h"

namespace pssm {
namespace {

constexpr double kRankTolerance = 1e-12;

void countGroups(const Matrix& X, const std::vector<int>& group, int& nA, int& nB) {
  if (Eigen::Index(group.size()) != X.cols())
    throw InvalidArgument("Hotelling: " + std::to_string(group.size()) + " labels for " + std::to_string(X.cols()) +
                          " observations");
  if (!X.allFinite()) throw InvalidArgument("Hotelling: data have non-finite entries");
  nA = nB = 0;
  for (int g : group) {
    if (g == 0)
      ++nA;
    else if (g == 1)
      ++nB;
    else
      throw InvalidArgument("Hotelling: group labels must be 0 or 1, got " + std::to_string(g));
  }
  if (nA < 1 || nB < 1 || nA + nB < 3)
    throw InvalidArgument("Hotelling: need both groups non-empty and at least 3 observations (nA=" +
                          std::to_string(nA) + ", nB=" + std::to_string(nB) + ")");
}

// Group means and the pooled covariance W.
void groupMoments(const Matrix& X, const std::vector<int>& group, int nA, int nB, Vector& d, Matrix& W) {
  const Eigen::Index p = X.rows();
  Vector mA = Vector::Zero(p), mB = Vector::Zero(p);
  for (Eigen::Index i = 0; i < X.cols(); ++i) (group[std::size_t(i)] ? mB : mA) += X.col(i);
  mA /= double(nA);
  mB /= double(nB);
  W = Matrix::Zero(p, p);
  for (Eigen::Index i = 0; i < X.cols(); ++i) {
    const Vector r = X.col(i) - (group[std::size_t(i)] ? mB : mA);
    W.noalias() += r * r.transpose();
  }
  W /= double(nA + nB - 2 > 0 ? nA + nB - 2 : 1);
  d = mB - mA;
}

// w = W^+ d with eigenvalues below kRankTolerance * max treated as zero.
Vector pseudoSolve(const Matrix& W, const Vector& d) {
  Eigen::SelfAdjointEigenSolver<Matrix> eig(W);
  if (eig.info() != Eigen::Success) throw NumericalError("Hotelling: eigen-decomposition of the pooled covariance failed");
  const Vector& lambda = eig.eigenvalues();
  const double top = lambda.size() ? lambda.maxCoeff() : 0.0;
  Vector coef = eig.eigenvectors().transpose() * d;
  for (Eigen::Index i = 0; i < coef.size(); ++i)
    coef(i) = (top > 0 && lambda(i) > kRankTolerance * top) ? coef(i) / lambda(i) : 0.0;
  return eig.eigenvectors() * coef;
}

}  // namespace

double hotellingT2(const Matrix& X, const std::vector<int>& group) {
  int nA = 0, nB = 0;
  countGroups(X, group, nA, nB);
  Vector d;
  Matrix W;
  groupMoments(X, group, nA, nB, d, W);
  const double t2 = double(nA) * double(nB) / double(nA + nB) * d.dot(pseudoSolve(W, d));
  return t2 > 0 ? t2 : 0.0;
}

HotellingResult hotellingTwoSample(const Matrix& X, const std::vector<int>& group) {
  HotellingResult r;
  countGroups(X, group, r.nA, r.nB);
  const int n = r.nA + r.nB;
  const int p = int(X.rows());
  if (r.nA < 2 || r.nB < 2)
    throw InvalidArgument("Hotelling: each group needs at least 2 members (nA=" + std::to_string(r.nA) +
                          ", nB=" + std::to_string(r.nB) + ")");
  if (p < 1 || p > n - 2)
    throw InvalidArgument("Hotelling: the F test needs 1 <= p <= nA + nB - 2 variables (p=" + std::to_string(p) +
                          ", nA + nB=" + std::to_string(n) + ")");
  r.t2 = hotellingT2(X, group);
  r.df1 = p;
  r.df2 = n - p - 1;
  r.f = double(n - p - 1) / (double(p) * double(n - 2)) * r.t2;
  r.pValue = fDistributionUpperTail(r.f, r.df1, r.df2);
  return r;
}

std::vector<int> permutedLabels(const std::vector<int>& group, std::uint64_t seed, int k) {
  std::vector<int> labels = group;
  Random rng(deriveSeed(seed, std::uint64_t(k)));
  rng.shuffle(labels);
  return labels;
}

double permutationPValue(int exceed, int permutations) {
  if (permutations < 1 || exceed < 0 || exceed > permutations)
    throw InvalidArgument("permutationPValue: need 0 <= B <= P and P >= 1");
  return (double(exceed) + 1.0) / (double(permutations) + 1.0);
}

WhitenedBlock::WhitenedBlock(const Matrix& X) {
  const Matrix Y = X.colwise() - X.rowwise().mean();
  Eigen::SelfAdjointEigenSolver<Matrix> eig(Y * Y.transpose());
  if (eig.info() != Eigen::Success) throw NumericalError("Hotelling: eigen-decomposition of the total scatter failed");
  const Vector& lambda = eig.eigenvalues();
  const double top = lambda.size() ? lambda.maxCoeff() : 0.0;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (top > 0 && lambda(i) > kRankTolerance * top) keep.push_back(i);
  Z_.resize(Eigen::Index(keep.size()), X.cols());
  for (std::size_t r = 0; r < keep.size(); ++r)
    Z_.row(Eigen::Index(r)) = eig.eigenvectors().col(keep[r]).transpose() * Y / std::sqrt(lambda(keep[r]));
}

double WhitenedBlock::q(const std::vector<int>& group) const {
  // The whitened data sum to zero, so mean_B - mean_A = sum_B * n / (nA nB).
  Vector sumB = Vector::Zero(Z_.rows());
  int nB = 0;
  for (Eigen::Index i = 0; i < Z_.cols(); ++i)
    if (group[std::size_t(i)]) {
      sumB += Z_.col(i);
      ++nB;
    }
  const int n = int(Z_.cols()), nA = n - nB;
  if (nA == 0 || nB == 0) return 0.0;
  const double scale = double(n) / (double(nA) * double(nB));
  return sumB.squaredNorm() * scale * scale;
}

double hotellingPermutationPValue(const Matrix& X, const std::vector<int>& group, const PermutationOptions& options) {
  int nA = 0, nB = 0;
  countGroups(X, group, nA, nB);
  if (options.permutations < 1) throw InvalidArgument("Hotelling: permutations must be >= 1");
  const WhitenedBlock block(X);
  const double observed = block.q(group);
  std::vector<char> exceeds(std::size_t(options.permutations), 0);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < options.permutations; ++k)
    exceeds[std::size_t(k)] = block.q(permutedLabels(group, options.seed, k)) >= observed * (1.0 - 1e-10);
  int B = 0;
  for (char e : exceeds) B += e;
  return permutationPValue(B, options.permutations);
}

Vector ldaDirection(const Matrix& X, const std::vector<int>& group) {
  int nA = 0, nB = 0;
  countGroups(X, group, nA, nB);
  Vector d;
  Matrix W;
  groupMoments(X, group, nA, nB, d, W);
  Vector w = pseudoSolve(W, d);
  const double norm = w.norm();
  if (!(norm > 0)) return Vector::Zero(X.rows());
  return w / norm;
}

}  // namespace pssm
