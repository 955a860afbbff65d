// Correspondence error against ground-truth points (docs/algorithms/correspondence-error.md).
#include "pssm/Analyze/CorrespondenceError.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <utility>

#include "pssm/Alignment/Procrustes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Statistics/ParallelAnalysis.h"

namespace pssm {
namespace {

double squaredDistance(const PointMatrix& a, Eigen::Index i, const PointMatrix& b, Eigen::Index j) {
  return (a.row(i) - b.row(j)).squaredNorm();
}

// Mean over the rows of `p` of the distance to the nearest other row.
double meanNearestNeighbourDistance(const PointMatrix& p) {
  const Eigen::Index n = p.rows();
  double sum = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) best = std::min(best, squaredDistance(p, i, p, j));
    sum += std::sqrt(best);
  }
  return sum / double(n);
}

// Indices and squared distances of the k rows of `g` nearest to row i of `p`, nearest first
// (ties by the lower index, so the result does not depend on anything but the data).
void nearestRows(const PointMatrix& g, const PointMatrix& p, Eigen::Index i, int k, std::vector<Eigen::Index>& idx,
                 std::vector<double>& d2) {
  idx.assign(std::size_t(k), -1);
  d2.assign(std::size_t(k), std::numeric_limits<double>::infinity());
  for (Eigen::Index j = 0; j < g.rows(); ++j) {
    const double d = squaredDistance(p, i, g, j);
    if (!(d < d2.back())) continue;
    std::size_t slot = std::size_t(k) - 1;
    while (slot > 0 && d < d2[slot - 1]) {
      d2[slot] = d2[slot - 1];
      idx[slot] = idx[slot - 1];
      --slot;
    }
    d2[slot] = d;
    idx[slot] = j;
  }
}

// The position on the reference of the ground-truth parameter that point x of shape `g` lands on:
// a moving-least-squares affine map fitted to x's k nearest ground-truth points (weights
// 1/(d^2 + eps), so it reproduces a ground-truth point exactly), applied to x. Ridge on the
// linear part keeps it defined when the neighbours are coplanar/collinear (flat patches).
Eigen::RowVectorXd mapToReference(const PointMatrix& g, const PointMatrix& ref, const PointMatrix& p, Eigen::Index i,
                                  int k, std::vector<Eigen::Index>& idx, std::vector<double>& d2) {
  nearestRows(g, p, i, k, idx, d2);
  const int D = int(g.cols());
  const double eps = 1e-12 * std::max(d2.back(), std::numeric_limits<double>::min());
  Eigen::VectorXd w(k);
  for (int j = 0; j < k; ++j) w(j) = 1.0 / (d2[std::size_t(j)] + eps);
  w /= w.sum();
  Eigen::RowVectorXd cg = Eigen::RowVectorXd::Zero(D), cr = Eigen::RowVectorXd::Zero(D);
  for (int j = 0; j < k; ++j) {
    cg += w(j) * g.row(idx[std::size_t(j)]);
    cr += w(j) * ref.row(idx[std::size_t(j)]);
  }
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(D, D), B = Eigen::MatrixXd::Zero(D, D);
  for (int j = 0; j < k; ++j) {
    const Eigen::RowVectorXd a = g.row(idx[std::size_t(j)]) - cg;
    const Eigen::RowVectorXd b = ref.row(idx[std::size_t(j)]) - cr;
    C.noalias() += w(j) * a.transpose() * a;
    B.noalias() += w(j) * a.transpose() * b;
  }
  const double lambda = 1e-6 * C.trace() / D;
  if (!(lambda > 0)) return cr;  // all neighbours coincide
  C.diagonal().array() += lambda;
  const Eigen::MatrixXd M = C.ldlt().solve(B);
  return cr + (p.row(i) - cg) * M;
}

std::string stemOf(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::string g4(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

CorrespondenceErrorResult computeCorrespondenceError(const std::vector<PointMatrix>& particles,
                                                     const std::vector<PointMatrix>& groundTruth,
                                                     const CorrespondenceErrorOptions& o,
                                                     const std::vector<PointMatrix>& referenceSets) {
  const std::size_t N = particles.size();
  if (N < 2) throw InvalidArgument("correspondence error: need at least 2 shapes, got " + std::to_string(N));
  if (groundTruth.size() != N)
    throw InvalidArgument("correspondence error: " + std::to_string(groundTruth.size()) + " ground-truth sets for " +
                          std::to_string(N) + " particle sets");
  const Eigen::Index np = particles.front().rows(), ng = groundTruth.front().rows();
  const int D = int(particles.front().cols());
  if (D != 2 && D != 3) throw InvalidArgument("correspondence error: points must have 2 or 3 coordinates");
  if (np < 2) throw InvalidArgument("correspondence error: need at least 2 particles per shape");
  if (ng < 3) throw InvalidArgument("correspondence error: need at least 3 ground-truth points per shape");
  for (std::size_t s = 0; s < N; ++s) {
    const std::string which = "shape " + std::to_string(s + 1);
    if (particles[s].rows() != np || particles[s].cols() != D)
      throw InvalidArgument("correspondence error: " + which + " has " + std::to_string(particles[s].rows()) + " x " +
                            std::to_string(particles[s].cols()) + " particles, shape 1 has " + std::to_string(np) +
                            " x " + std::to_string(D));
    if (groundTruth[s].rows() != ng || groundTruth[s].cols() != D)
      throw InvalidArgument("correspondence error: " + which + " has " + std::to_string(groundTruth[s].rows()) +
                            " x " + std::to_string(groundTruth[s].cols()) + " ground-truth points, shape 1 has " +
                            std::to_string(ng) + " x " + std::to_string(D));
    if (!particles[s].allFinite() || !groundTruth[s].allFinite())
      throw InvalidArgument("correspondence error: " + which + " has a non-finite coordinate");
  }
  if (!referenceSets.empty()) {
    if (referenceSets.size() != N)
      throw InvalidArgument("correspondence error: " + std::to_string(referenceSets.size()) +
                            " reference ground-truth sets for " + std::to_string(N) + " shapes");
    for (std::size_t s = 0; s < N; ++s)
      if (referenceSets[s].rows() != ng || referenceSets[s].cols() != D || !referenceSets[s].allFinite())
        throw InvalidArgument("correspondence error: the reference ground truth of shape " + std::to_string(s + 1) +
                              " does not match its ground truth's size or is not finite");
  }
  if (!(o.coverageSpacings > 0)) throw InvalidArgument("correspondence error: coverage spacings must be > 0");

  CorrespondenceErrorResult r;
  r.available = true;
  r.shapes = int(N);
  r.particles = int(np);
  r.groundTruthPoints = int(ng);
  r.dims = D;
  r.coverageSpacings = o.coverageSpacings;

  // Reference configuration: similarity Procrustes of the ground-truth sets (they correspond by
  // construction).
  ProcrustesOptions po;
  po.scaling = true;
  r.reference = generalizedProcrustes(referenceSets.empty() ? groundTruth : referenceSets, po).mean;

  const int k = int(std::min<Eigen::Index>(ng, o.neighbours > 0 ? o.neighbours : (D == 2 ? 4 : 8)));
  std::vector<PointMatrix> mapped(N, PointMatrix(np, D));
  r.shapeSpacing.resize(Eigen::Index(N));
  r.uncoveredFraction.resize(Eigen::Index(N));
  r.largestGap.resize(Eigen::Index(N));
#pragma omp parallel for schedule(dynamic)
  for (long long s = 0; s < (long long)N; ++s) {
    const PointMatrix& P = particles[std::size_t(s)];
    const PointMatrix& G = groundTruth[std::size_t(s)];
    std::vector<Eigen::Index> idx;
    std::vector<double> d2;
    for (Eigen::Index i = 0; i < np; ++i) mapped[std::size_t(s)].row(i) = mapToReference(G, r.reference, P, i, k, idx, d2);
    // Coverage: ground-truth points far from every particle, in this shape's own mean spacing.
    const double h = meanNearestNeighbourDistance(P);
    int uncovered = 0;
    double gap = 0;
    for (Eigen::Index j = 0; j < ng; ++j) {
      nearestRows(P, G, j, 1, idx, d2);
      const double d = std::sqrt(d2.front());
      gap = std::max(gap, d);
      if (d > o.coverageSpacings * h) ++uncovered;
    }
    r.shapeSpacing(s) = h;
    r.uncoveredFraction(s) = double(uncovered) / double(ng);
    r.largestGap(s) = h > 0 ? gap / h : std::numeric_limits<double>::infinity();
  }

  r.meanPositions = PointMatrix::Zero(np, D);
  for (std::size_t s = 0; s < N; ++s) r.meanPositions += mapped[s];
  r.meanPositions /= double(N);
  r.meanSpacing = meanNearestNeighbourDistance(r.meanPositions);
  if (!(r.meanSpacing > 0))
    throw InvalidArgument("correspondence error: every particle maps to the same reference position (zero spacing)");

  r.spread.resize(np);
  r.error.resize(np);
  r.maxDeviation.resize(np);
  r.worstShape.assign(std::size_t(np), 0);
  Vector shapeSum = Vector::Zero(Eigen::Index(N));
  for (Eigen::Index i = 0; i < np; ++i) {
    double sum = 0, worst = -1;
    for (std::size_t s = 0; s < N; ++s) {
      const double d2 = (mapped[s].row(i) - r.meanPositions.row(i)).squaredNorm();
      sum += d2;
      shapeSum(Eigen::Index(s)) += d2;
      if (d2 > worst) {
        worst = d2;
        r.worstShape[std::size_t(i)] = int(s);
      }
    }
    r.spread(i) = std::sqrt(sum / double(N));
    r.error(i) = r.spread(i) / r.meanSpacing;
    r.maxDeviation(i) = std::sqrt(worst) / r.meanSpacing;
  }
  r.shapeError = (shapeSum / double(np)).cwiseSqrt() / r.meanSpacing;
  const std::vector<double> e(r.error.data(), r.error.data() + np);
  r.median = percentileOf(e, 50);
  r.p90 = percentileOf(e, 90);
  r.max = r.error.maxCoeff();
  r.mean = r.error.mean();
  for (std::size_t s = 0; s < N; ++s) r.subjectNames.push_back("shape_" + std::to_string(s + 1));
  return r;
}

CorrespondenceErrorResult correspondenceErrorFromFiles(const std::vector<std::string>& particleFiles,
                                                       const std::vector<std::string>& groundTruthFiles,
                                                       const std::vector<std::string>& transformFiles, int dims,
                                                       const CorrespondenceErrorOptions& options) {
  if (groundTruthFiles.size() != particleFiles.size())
    throw InvalidArgument(std::to_string(groundTruthFiles.size()) + " ground-truth files for " +
                          std::to_string(particleFiles.size()) + " particle files (one per shape, same order)");
  if (!transformFiles.empty() && transformFiles.size() != particleFiles.size())
    throw InvalidArgument(std::to_string(transformFiles.size()) + " ground-truth transforms for " +
                          std::to_string(particleFiles.size()) + " particle files (one per shape, same order)");
  if (particleFiles.size() < 2)
    throw InvalidArgument("correspondence error: need at least 2 shapes, got " + std::to_string(particleFiles.size()));
  const int D = dims > 0 ? dims : int(readParticles(particleFiles.front(), 0).cols());
  const std::vector<PointMatrix> particles = readParticleSet(particleFiles, D);
  std::vector<PointMatrix> gt, asRead;
  for (const auto& f : groundTruthFiles) {
    gt.push_back(readParticles(f, D));
    if (gt.back().rows() != gt.front().rows())
      throw ParseError(f, 0, "", "has " + std::to_string(gt.back().rows()) + " ground-truth points but '" +
                                     groundTruthFiles.front() + "' has " + std::to_string(gt.front().rows()) +
                                     " (row k of every ground-truth file must be the same parameter value)");
  }
  if (!transformFiles.empty()) asRead = gt;
  for (std::size_t s = 0; s < transformFiles.size(); ++s) {
    const Matrix4 T = readTransformText(transformFiles[s]);
    // T maps the particles' frame to the ground truth's; the ground truth moves by T^-1.
    Matrix A(D, D);
    Vector t(D);
    for (int a = 0; a < D; ++a) {
      for (int b = 0; b < D; ++b) A(a, b) = T(a, b);
      t(a) = T(a, 3);
    }
    const Eigen::FullPivLU<Matrix> lu(A);
    if (!lu.isInvertible() || !T.allFinite())
      throw ParseError(transformFiles[s], 0, "", "the transform is not invertible");
    const Matrix Ainv = lu.inverse();
    for (Eigen::Index j = 0; j < gt[s].rows(); ++j) {
      const Vector x = gt[s].row(j).transpose();
      gt[s].row(j) = (Ainv * (x - t)).transpose();
    }
  }
  CorrespondenceErrorResult r = computeCorrespondenceError(particles, gt, options, asRead);
  r.subjectNames.clear();
  for (const auto& f : particleFiles) r.subjectNames.push_back(stemOf(f));
  r.particleFiles = particleFiles;
  r.groundTruthFiles = groundTruthFiles;
  r.transformFiles = transformFiles;
  return r;
}

std::string correspondenceErrorSummary(const CorrespondenceErrorResult& r) {
  if (!r.available) return "correspondence error: not computed (no ground truth)\n";
  std::ostringstream o;
  const Eigen::Index worst = [&] {
    Eigen::Index w = 0;
    r.uncoveredFraction.maxCoeff(&w);
    return w;
  }();
  o << "correspondence error (mean spacings): median " << g4(r.median) << "  p90 " << g4(r.p90)
    << "  max " << g4(r.max) << "  mean " << g4(r.mean) << "  (" << r.shapes << " shapes x "
    << r.particles << " particles, " << r.groundTruthPoints << " ground-truth points)\n";
  o << "ground truth farther than " << g4(r.coverageSpacings)
    << " spacings from every particle: mean " << g4(r.uncoveredFraction.mean()) << ", worst "
    << g4(r.uncoveredFraction(worst)) << " (" << r.subjectNames[std::size_t(worst)]
    << "); largest gap " << g4(r.largestGap.maxCoeff()) << " spacings\n";
  return o.str();
}

}  // namespace pssm
