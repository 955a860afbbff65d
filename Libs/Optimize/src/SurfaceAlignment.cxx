#include "pssm/Optimize/SurfaceAlignment.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "PointGrid.h"
#include "pssm/Alignment/Similarity.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
constexpr double kAlignedDegrees = 20.0;  ///< identity start turned less than this: already aligned
constexpr double kAlignedRmsRatio = 2.0;  ///< ... and within this factor of the best RMS
constexpr Eigen::Index kSourcePoints = 800;
constexpr double kTrimFraction = 0.8;     ///< each ICP fit uses the closest 80% of the pairs
constexpr double kStartTurnDegrees = 15;  ///< principal-axes starts are also tried turned by +-15 degrees

template <unsigned D>
struct Similarity {
  double s = 1;
  MatrixD<D> R = MatrixD<D>::Identity();
  PointD<D> t = PointD<D>::Zero();
  PointD<D> operator()(const PointD<D>& x) const { return s * (R * x) + t; }
};

/// Least-squares similarity mapping rows of A onto rows of B (Alignment's alignPoints; det R = +1).
template <unsigned D>
Similarity<D> fit(const PositionsD<D>& A, const PositionsD<D>& B, bool scaling) {
  const SimilarityTransform t = alignPoints(PointMatrix(A), PointMatrix(B), scaling);
  Similarity<D> T;
  T.s = t.scale;
  T.R = t.rotation;
  T.t = t.translation;
  return T;
}

template <unsigned D>
double extentOf(const PositionsD<D>& P) {
  return (P.colwise().maxCoeff() - P.colwise().minCoeff()).maxCoeff();
}

template <unsigned D>
struct Icp {
  const PositionsD<D>& ref;
  const detail::PointGrid<D>& refGrid;
  int maxIterations;
  double tolerance;

  /// ICP of `src` onto ref from T, keeping T's scale: each iteration pairs every source point
  /// with its nearest reference sample and fits the rotation and translation to the closest
  /// kTrimFraction of the pairs. A free scale lets nearest-point ICP shrink the source onto part
  /// of the reference (2D fingers turned by 90 degrees: scale 0.05-0.5); unmatched parts (a
  /// finger that is longer on one shape) must not pull the fit. Returns the RMS of the last pairing.
  double run(const PositionsD<D>& src, Similarity<D>& T, int& iterations, bool& converged) const {
    const Eigen::Index n = src.rows();
    const Eigen::Index keep = std::clamp<Eigen::Index>(Eigen::Index(kTrimFraction * double(n)), std::min<Eigen::Index>(n, D + 1), n);
    std::vector<Eigen::Index> match(static_cast<std::size_t>(n));
    std::vector<std::pair<double, Eigen::Index>> order(static_cast<std::size_t>(n));
    PositionsD<D> A(keep, int(D)), B(keep, int(D));
    double previous = std::numeric_limits<double>::infinity(), rms = previous;
    converged = false;
    for (iterations = 0; iterations < maxIterations; ++iterations) {
      double sum = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const auto [d, j] = refGrid.nearest(T(src.row(i).transpose()));
        match[std::size_t(i)] = j;
        order[std::size_t(i)] = {d, i};
        sum += d * d;
      }
      rms = std::sqrt(sum / double(n));
      if (std::isfinite(previous) && std::abs(previous - rms) <= tolerance * std::max(previous, 1e-300)) {
        converged = true;
        break;
      }
      previous = rms;
      // closest pairs first (ties by index: the same fit for any thread count)
      std::sort(order.begin(), order.end());
      for (Eigen::Index k = 0; k < keep; ++k) {
        const Eigen::Index i = order[std::size_t(k)].second;
        A.row(k) = T.s * src.row(i);
        B.row(k) = ref.row(match[std::size_t(i)]);
      }
      const double s = T.s;
      T = fit<D>(A, B, false);
      T.s = s;
    }
    return rms;
  }
};

/// Rotation by `degrees` in the plane of coordinate axes a and b.
template <unsigned D>
MatrixD<D> planeRotation(int a, int b, double degrees) {
  const double r = degrees * 3.14159265358979323846 / 180.0;
  MatrixD<D> Q = MatrixD<D>::Identity();
  Q(a, a) = Q(b, b) = std::cos(r);
  Q(a, b) = -std::sin(r);
  Q(b, a) = std::sin(r);
  return Q;
}

/// Principal axes (columns, eigenvalues ascending) of the centred points.
template <unsigned D>
MatrixD<D> axesOf(const PositionsD<D>& P, const PointD<D>& c) {
  MatrixD<D> C = MatrixD<D>::Zero();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const PointD<D> d = P.row(i).transpose() - c;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<MatrixD<D>> eig(C);
  return eig.eigenvectors();
}

template <unsigned D>
double rmsTo(const PositionsD<D>& P, const detail::PointGrid<D>& grid) {
  double sum = 0;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double d = grid.nearest(P.row(i).transpose()).first;
    sum += d * d;
  }
  return std::sqrt(sum / double(std::max<Eigen::Index>(P.rows(), 1)));
}
}  // namespace

template <unsigned D>
SurfaceAlignmentResult<D> alignSurfaces(const std::vector<PositionsD<D>>& samples, bool scaling, int maxIterations,
                                        double tolerance) {
  const std::size_t N = samples.size();
  SurfaceAlignmentResult<D> out;
  out.toReference.assign(N, TransformD<D>::Identity());
  out.rms.assign(N, 0.0);
  out.iterations.assign(N, 0);
  out.converged.assign(N, true);
  if (N == 0) return out;
  for (std::size_t s = 0; s < N; ++s)
    if (samples[s].rows() < Eigen::Index(D + 1))
      throw InvalidArgument("surface alignment: shape " + std::to_string(s) + " has " +
                            std::to_string(samples[s].rows()) + " surface samples, fewer than " + std::to_string(D + 1));
  const PositionsD<D>& ref = samples[0];
  double extent = extentOf<D>(ref);
  for (const auto& P : samples) extent = std::max(extent, extentOf<D>(P));
  const double cell = std::max(extentOf<D>(ref), 1e-12) / std::sqrt(double(ref.rows()));
  const PointD<D> cr = ref.colwise().mean().transpose();
  const MatrixD<D> Ar = axesOf<D>(ref, cr);
  const double vr = (ref.rowwise() - cr.transpose()).squaredNorm() / double(ref.rows());
  // sign patterns of the principal axes that keep det = +1
  std::vector<MatrixD<D>> flips;
  for (unsigned m = 0; m < (1u << D); ++m) {
    MatrixD<D> F = MatrixD<D>::Identity();
    for (unsigned a = 0; a < D; ++a)
      if (m & (1u << a)) F(a, a) = -1;
    if (F.determinant() > 0) flips.push_back(F);
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (long sl = 1; sl < long(N); ++sl) {
    const std::size_t s = std::size_t(sl);
    // the reference grid must span this shape's samples too wherever ICP moves them
    const detail::PointGrid<D> refGrid(ref, cell, 4 * extent + 1e-12);
    const Icp<D> icp{ref, refGrid, maxIterations, tolerance};
    // ICP moves an even subsample of at most kSourcePoints (the reference keeps all its samples)
    const PositionsD<D>& all = samples[s];
    const Eigen::Index m = std::min<Eigen::Index>(all.rows(), kSourcePoints);
    PositionsD<D> src(m, int(D));
    for (Eigen::Index k = 0; k < m; ++k) src.row(k) = all.row(k * all.rows() / m);
    const PointD<D> cs = src.colwise().mean().transpose();
    const MatrixD<D> As = axesOf<D>(src, cs);
    const double vs = (src.rowwise() - cs.transpose()).squaredNorm() / double(src.rows());
    const double s0 = scaling && vs > 0 ? std::sqrt(vr / vs) : 1.0;
    std::vector<Similarity<D>> starts;
    Similarity<D> id;
    id.s = s0;
    id.t = cr - s0 * cs;
    starts.push_back(id);
    // every proper principal-axes match, also turned by +-kStartTurnDegrees in each coordinate
    // plane (shapes that differ, such as fingers of other lengths, tilt the axes by a few degrees
    // and ICP from the match alone can stop 5-7 degrees off)
    std::vector<MatrixD<D>> turns{MatrixD<D>::Identity()};
    for (int a = 0; a < int(D); ++a)
      for (int b = a + 1; b < int(D); ++b)
        for (double sign : {-1.0, 1.0}) turns.push_back(planeRotation<D>(a, b, sign * kStartTurnDegrees));
    for (const auto& F : flips)
      for (const auto& Q : turns) {
        Similarity<D> T;
        T.s = s0;
        T.R = Q * Ar * F * As.transpose();
        T.t = cr - s0 * (T.R * cs);
        starts.push_back(T);
      }
    // in 2D also every 30 degrees about the centroids: when the principal axes are nearly
    // degenerate (a palm with spread fingers) the axes of two shapes that differ can disagree by
    // any angle
    if constexpr (D == 2)
      for (int k = 1; k < 12; ++k) {
        Similarity<D> T;
        T.s = s0;
        T.R = planeRotation<D>(0, 1, 30.0 * k);
        T.t = cr - s0 * (T.R * cs);
        starts.push_back(T);
      }
    const double cellS = std::max(extentOf<D>(all), 1e-12) / std::sqrt(double(all.rows()));
    struct Fit {
      Similarity<D> T;
      double score;
      int iterations;
      bool converged;
    };
    std::vector<Fit> fits;
    for (auto T : starts) {
      int it = 0;
      bool conv = false;
      icp.run(src, T, it, conv);
      // symmetric score: src -> ref and ref -> src (a shape must not hide inside a larger one)
      // (scored with every sample of the shape, not only the ICP subsample)
      PositionsD<D> moved(all.rows(), int(D));
      for (Eigen::Index i = 0; i < all.rows(); ++i) moved.row(i) = T(all.row(i).transpose()).transpose();
      const detail::PointGrid<D> movedGrid(moved, cellS * T.s, 4 * extent + 1e-12);
      fits.push_back({T, 0.5 * (rmsTo<D>(moved, refGrid) + rmsTo<D>(ref, movedGrid)), it, conv});
    }
    // The lowest score wins, except that an input pose that is already aligned is kept: when ICP
    // from the identity turns the shape by less than kAlignedDegrees and fits within
    // kAlignedRmsRatio of the best start. A near-symmetric shape (an ellipsoid with two similar
    // radii) can fit a little better with its axes exchanged; taking that would exchange
    // corresponding regions between shapes of a cohort that was aligned to begin with.
    std::size_t win = 0;
    for (std::size_t k = 1; k < fits.size(); ++k)
      if (fits[k].score < fits[win].score) win = k;
    const double degrees = rotationDegrees<D>(fits[0].T.R);
    if (degrees < kAlignedDegrees && fits[0].score <= kAlignedRmsRatio * fits[win].score) win = 0;
    const Fit& f = fits[win];
    TransformD<D> M = TransformD<D>::Identity();
    M.template topLeftCorner<int(D), int(D)>() = f.T.s * f.T.R;
    M.template topRightCorner<int(D), 1>() = f.T.t;
    out.toReference[s] = M;
    out.rms[s] = f.score;
    out.iterations[s] = f.iterations;
    out.converged[s] = f.converged;
  }
  return out;
}

template SurfaceAlignmentResult<2> alignSurfaces<2>(const std::vector<PositionsD<2>>&, bool, int, double);
template SurfaceAlignmentResult<3> alignSurfaces<3>(const std::vector<PositionsD<3>>&, bool, int, double);

}  // namespace pssm
