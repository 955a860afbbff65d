#pragma once
// Surface (sampling) entropy of one particle: the Parzen-window density of its neighbours with
// an adaptive, per-particle kernel width sigma (dissertation §2.1.2; reference notes §4.2, §4.3,
// §4.7). Pure Eigen; the optimizer gathers the neighbours. See docs/algorithms/entropy-terms.md.
//
//   E_i(x)  = log( eps + sum_j w_j k_j exp(-k_j^2 d_ij(x)^2 / (2 sigma_i^2)) )
//   dE_i/dx = -( sum_j w_j k_j^3 exp(...) o_ij ) / ( sigma_i^2 (eps + A) ),   o_ij = grad_x (d_ij^2 / 2)
//
// with w_j the angular (or virtual-particle) weight, k_j the curvature scale of the pair and
// sigma_i held fixed during the particle's update (the density "lags", dissertation eq. 2.5).
// Minimising E_i over x spreads the particles: it is the particle's share of the negative
// entropy. Euclidean distance by default; a domain with its own (geodesic) distance supplies the
// pair offsets (SurfaceDomain::distanceOffset).
#include <limits>
#include <vector>

#include "pssm/Particles/Geometry.h"
#include "pssm/Particles/SurfaceDomain.h"

namespace pssm {

/// One neighbour of a particle (a real particle of the same domain or a virtual one).
template <unsigned D>
struct SamplingNeighbor {
  PointD<D> position = PointD<D>::Zero();
  double weight = 1.0;  ///< angular weight in [0, 1] (virtual particles: their own weight)
  double kappa = 1.0;   ///< curvature scale of the pair (1 = none)
  int index = -1;       ///< particle index in its domain; -1 for a virtual particle
  /// SurfaceDomain::locateKey of `position` (-1: Euclidean offset for this pair).
  int key = -1;
  /// The pair offset at the particle's current position, when the caller already computed it
  /// (the keyed refinement does); estimateSigma and evaluate use it, energy (trial positions)
  /// never does.
  bool hasOffset = false;
  PointD<D> offset = PointD<D>::Zero();
  /// SurfaceDomain::distanceSource for the particle's key `sourceKey` (-1: none): at any position
  /// located on that key the offset is (I - n n^T)(x - source), n = sourceNormal.
  int sourceKey = -1;
  PointD<D> source = PointD<D>::Zero(), sourceNormal = PointD<D>::Zero();
};

struct SurfaceEntropyOptions {
  double kernelDimension = 3;       ///< M in the Parzen likelihood (the ambient dimension)
  double densityEpsilon = 1e-12;    ///< eps in E_i: keeps log finite for an isolated particle
  double sigmaPrecision = 1e-6;     ///< Newton stops when |sigma_new / sigma - 1| <= this
  int maxNewtonIterations = 30;
  double minSigma = 1e-4;           ///< absolute floor on sigma (physical units)
  double maxSigma = std::numeric_limits<double>::infinity();  ///< ceiling (max radius / 3)
  double maxMoveFactor = 0.1;       ///< largest safe step = factor * sigma / mean kappa
};

template <unsigned D>
class SurfaceEntropy {
public:
  using Point = PointD<D>;
  using Neighbors = std::vector<SamplingNeighbor<D>>;

  /// `domain`: null or a Euclidean domain -> Euclidean offsets; otherwise the domain's
  /// distanceOffset() (not owned). Virtual particles (index -1) always use Euclidean offsets:
  /// they are mirror images off the surface.
  explicit SurfaceEntropy(SurfaceEntropyOptions options = {}, const SurfaceDomain<D>* domain = nullptr)
      : options_(options),
        distance_(domain && !domain->euclidean() ? domain : nullptr),
        locates_(distance_ && distance_->locatesPoints()) {}

  const SurfaceEntropyOptions& options() const { return options_; }

  /// o_ij = grad_xi(d_ij^2 / 2) (Euclidean: xi - xj, else the domain's). On a domain that
  /// locatesPoints(), `xKey` is its locateKey of xi and the domain's distance is used only when
  /// both keys are >= 0 (else Euclidean); the offset is infinite when the pair is beyond the
  /// domain's intrinsic range, and such a pair has no weight. Other domains ignore the keys.
  Point offset(const Point& xi, int xKey, const SamplingNeighbor<D>& nb) const {
    if (!distance_ || nb.index < 0) return xi - nb.position;
    if (!locates_) return distance_->distanceOffset(xi, nb.position);
    if (xKey < 0 || nb.key < 0) return xi - nb.position;
    if (xKey == nb.sourceKey) {
      const Point v = xi - nb.source;
      return distance_->chordBlend(xi, nb.position, v - nb.sourceNormal.dot(v) * nb.sourceNormal);
    }
    return distance_->distanceOffset(xi, xKey, nb.position, nb.key);
  }
  Point offset(const Point& xi, const SamplingNeighbor<D>& nb) const { return offset(xi, -1, nb); }
  /// The offset at the particle's current position: the cached one when present.
  Point currentOffset(const Point& xi, int xKey, const SamplingNeighbor<D>& nb) const {
    return nb.hasOffset ? nb.offset : offset(xi, xKey, nb);
  }

  /// Kernel width maximising the local Parzen likelihood
  ///   L(s) = log(sum_j w_j exp(-k_j^2 d_j^2 / (2 s^2))) - M log s
  /// by safeguarded Newton on B - M s^2 A = 0 (A = sum w e, B = sum w (k d)^2 e), from `sigma0`.
  /// Returns sigma0 clamped when there is no neighbour with positive weight.
  double estimateSigma(const Point& x, const Neighbors& neighbors, double sigma0, int xKey = -1) const;

  struct Evaluation {
    double energy = 0;
    Point gradient = Point::Zero();
    double maxStep = 0;  ///< largest step the term considers safe
  };
  /// Energy, gradient and safe step at x for a fixed sigma.
  Evaluation evaluate(const Point& x, const Neighbors& neighbors, double sigma, int xKey = -1) const;
  /// Energy only (trial positions of the step control).
  double energy(const Point& x, const Neighbors& neighbors, double sigma, int xKey = -1) const;

private:
  SurfaceEntropyOptions options_;
  const SurfaceDomain<D>* distance_;
  bool locates_;
};

/// Curvature scale kappa(mc) = 1 + rho clamp((mc - lo)/(hi - lo), 0, 1) (notes §4.7; clamped so that
/// kappa stays in [1, 1 + rho]); 1 when rho = 0 or hi <= lo.
double curvatureScale(double mc, double rho, double lo, double hi);

extern template class SurfaceEntropy<2>;
extern template class SurfaceEntropy<3>;

}  // namespace pssm
