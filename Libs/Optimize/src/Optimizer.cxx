#include "pssm/Optimize/Optimizer.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "pssm/Common/Exceptions.h"
#include "pssm/Particles/Neighborhood.h"

namespace pssm {

template <unsigned D>
Optimizer<D>::Optimizer(ParticleSystem<D>& system, OptimizerOptions options,
                        typename FeatureShapeMatrix<D>::FeatureList features)
    : system_(system), options_(options), features_(std::move(features)) {
  options_.sampling.kernelDimension = double(D);
  ensureStateSizes();
}

template <unsigned D>
void Optimizer<D>::ensureStateSizes() {
  const std::size_t nd = std::size_t(system_.numDomains());
  state_.sigma.resize(nd);
  state_.timeStep.resize(nd);
  state_.maxTime.resize(nd, 1e30);
  state_.minTime.resize(nd, 1.0);
  state_.curvatureLow.resize(nd, 0.0);
  state_.curvatureHigh.resize(nd, 0.0);
  cache_.resize(nd);
  for (std::size_t dom = 0; dom < nd; ++dom) {
    const std::size_t n = std::size_t(system_.numParticles(system_.typeOf(int(dom))));
    state_.sigma[dom].resize(n, 0.0);
    state_.timeStep[dom].resize(n, 1.0);
  }
}

template <unsigned D>
double Optimizer<D>::maxRadius(int dom) const {
  const auto& domain = system_.domain(dom);
  return options_.maxRadiusFactor * (domain.upperBound() - domain.lowerBound()).maxCoeff();
}

template <unsigned D>
double Optimizer<D>::alphaAt(const PhaseSettings& phase, int t) {
  if (!phase.correspondence || !phase.correspondence->usesRegularization()) return 0.0;
  const int span = phase.regularizationIterations > 0 ? phase.regularizationIterations : phase.iterations;
  return regularizationAt(t + phase.regularizationOffset, span, phase.regularizationInterval,
                          phase.startRegularization, phase.endRegularization);
}

void validatePhaseSettings(const PhaseSettings& p) {
  const std::string where = "phase '" + p.name + "': ";
  auto fail = [&](const std::string& what) { throw InvalidArgument(where + what); };
  if (p.iterations < 0) fail("iterations must be >= 0, got " + std::to_string(p.iterations));
  if (!(p.weight >= 0) || !std::isfinite(p.weight)) fail("weight must be finite and >= 0");
  if (p.correspondence && p.correspondence->usesRegularization()) {
    if (!(p.startRegularization > 0) || !std::isfinite(p.startRegularization))
      fail("startRegularization must be finite and > 0");
    if (!(p.endRegularization > 0) || !std::isfinite(p.endRegularization))
      fail("endRegularization must be finite and > 0");
  }
  if (p.regularizationInterval < 1) fail("regularizationInterval must be >= 1");
  if (p.regularizationOffset < 0) fail("regularizationOffset must be >= 0, got " + std::to_string(p.regularizationOffset));
  if (p.regularizationIterations < 0)
    fail("regularizationIterations must be >= 0, got " + std::to_string(p.regularizationIterations));
  if (p.regularizationIterations > 0 && p.regularizationOffset + p.iterations > p.regularizationIterations)
    fail("regularizationOffset + iterations (" + std::to_string(p.regularizationOffset + p.iterations) +
         ") exceed regularizationIterations (" + std::to_string(p.regularizationIterations) + ")");
  if (!(p.criterion >= 0)) fail("criterion must be >= 0");
  if (p.patience < 0) fail("patience must be >= 0");
  if (p.procrustesInterval < 0) fail("procrustesInterval must be >= 0");
  if (!(p.curvatureStrength >= 0) || !std::isfinite(p.curvatureStrength))
    fail("curvatureStrength must be finite and >= 0");
}

template <unsigned D>
void Optimizer<D>::startPhase(const PhaseSettings& phase) {
  validatePhaseSettings(phase);
  ensureStateSizes();
  const int nd = system_.numDomains();
  for (int dom = 0; dom < nd; ++dom) {
    std::fill(state_.timeStep[std::size_t(dom)].begin(), state_.timeStep[std::size_t(dom)].end(), 1.0);
    state_.maxTime[std::size_t(dom)] = 1e30;
    state_.minTime[std::size_t(dom)] = 1.0;
    double lo = 0, hi = 0;
    if (phase.curvatureStrength > 0) {
      const int n = system_.numParticles(system_.typeOf(dom));
      double sum = 0, sum2 = 0;
      for (int i = 0; i < n; ++i) {
        const double mc = system_.domain(dom).curvatureMagnitude(system_.localPosition(dom, i));
        sum += mc;
        sum2 += mc * mc;
      }
      const double mean = n ? sum / n : 0, var = n ? std::max(0.0, sum2 / n - mean * mean) : 0;
      lo = mean - 2 * std::sqrt(var);
      hi = mean + 2 * std::sqrt(var);
    }
    state_.curvatureLow[std::size_t(dom)] = lo;
    state_.curvatureHigh[std::size_t(dom)] = hi;
  }
  state_.iteration = 0;
  state_.havePreviousEnergy = false;
  state_.saturation = 0;
}

template <unsigned D>
void Optimizer<D>::beforeIteration(const PhaseSettings& phase, int t, IterationRecord& rec) {
  if (phase.procrustesInterval > 0 && t % phase.procrustesInterval == 0) {
    const ProcrustesStatus st = system_.alignProcrustes(phase.procrustes);
    rec.procrustesRan = st.aligned;
    rec.procrustesConverged = !st.aligned || st.converged;
  }
  const int nd = system_.numDomains();
  corrGradient_.resize(std::size_t(nd));
  corrModel_.resize(std::size_t(nd));
  rec.alpha = alphaAt(phase, t);
  if (!phase.correspondence || phase.weight == 0.0 || system_.numShapes() < 2) {
    for (int dom = 0; dom < nd; ++dom) {
      const std::size_t n = std::size_t(system_.numParticles(system_.typeOf(dom)));
      corrGradient_[std::size_t(dom)].assign(n, PointD<D>::Zero());
      corrModel_[std::size_t(dom)].assign(n, MatrixD<D>::Zero());
    }
    rec.correspondenceEnergy = 0;
    return;
  }
  features_.build(system_);
  phase.correspondence->evaluate(features_.matrix(), rec.alpha > 0 ? rec.alpha : 1.0, eval_);
  rec.correspondenceEnergy = eval_.energy;
  const int rowsPer = features_.rowsPerParticle();
  if (phase.driftFree) removeCollectiveDrift(rowsPer);
#pragma omp parallel for schedule(dynamic, 1)
  for (int dom = 0; dom < nd; ++dom) {
    const int s = system_.shapeOf(dom), d = system_.typeOf(dom), n = system_.numParticles(d);
    auto& g = corrGradient_[std::size_t(dom)];
    auto& h = corrModel_[std::size_t(dom)];
    g.resize(std::size_t(n));
    h.resize(std::size_t(n));
    const double hs = eval_.curvature[s];
    for (int i = 0; i < n; ++i) {
      const Matrix& J = features_.jacobian(dom, i);
      const int r = features_.rowOf(system_, d, i);
      g[std::size_t(i)] = J.transpose() * eval_.gradient.col(s).segment(r, rowsPer);
      h[std::size_t(i)] = hs * (J.transpose() * J);
    }
  }
}

template <unsigned D>
void Optimizer<D>::removeCollectiveDrift(int rowsPer) {
  // Shape-space gradient blocks g_s of particle i (feature space) move shape s by
  // J_s P_s J_s^T g_s (P_s: tangent projector), so the ensemble's mean move is
  // sum_s A_s g_s, A_s = J_s P_s J_s^T. Subtracting c = (sum A_s)^+ sum A_s g_s from every g_s
  // leaves only moves that change the particles relative to each other: the correspondence term
  // can no longer slide particle i along the surface on every shape at once (out of a fingertip
  // whose length varies, say) -- where the ensemble sits is left to the sampling term.
  const int N = system_.numShapes();
  for (int d = 0; d < system_.domainsPerShape(); ++d) {
    const int n = system_.numParticles(d);
#pragma omp parallel for schedule(dynamic, 16)
    for (int i = 0; i < n; ++i) {
      const int r = features_.rowOf(system_, d, i);
      Matrix M = Matrix::Zero(rowsPer, rowsPer);
      Vector b = Vector::Zero(rowsPer);
      for (int sh = 0; sh < N; ++sh) {
        const int dom = system_.domainIndex(sh, d);
        if (system_.isDomainFixed(dom) || system_.isParticleFixed(dom, i)) continue;
        const PointD<D> nrm = system_.domain(dom).normal(system_.localPosition(dom, i));
        const Matrix& J = features_.jacobian(dom, i);
        const Matrix JP = J * (MatrixD<D>::Identity() - nrm * nrm.transpose());
        const Matrix A = JP * J.transpose();
        M += A;
        b += A * eval_.gradient.col(sh).segment(r, rowsPer);
      }
      Eigen::SelfAdjointEigenSolver<Matrix> eig(M);
      const Vector& lam = eig.eigenvalues();
      const double cut = 1e-9 * std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
      Vector coef = eig.eigenvectors().transpose() * b;
      for (int k = 0; k < rowsPer; ++k) coef[k] = lam[k] > cut ? coef[k] / lam[k] : 0.0;
      const Vector c = eig.eigenvectors() * coef;
      for (int sh = 0; sh < N; ++sh) eval_.gradient.col(sh).segment(r, rowsPer) -= c;
    }
  }
}

template <unsigned D>
void Optimizer<D>::refreshGeometry(int dom, bool curv, DomainCache& c) const {
  const auto& domain = system_.domain(dom);
  const std::size_t n = std::size_t(system_.numParticles(system_.typeOf(dom)));
  const auto ptr = system_.domainPointer(dom);
  if (c.domain != ptr || c.at.size() != n) {
    c = DomainCache{};
    c.domain = ptr;
    c.at.assign(n, PointD<D>::Constant(std::numeric_limits<double>::quiet_NaN()));
    c.normal.assign(n, PointD<D>::Zero());
    c.mc.assign(n, 0.0);
    c.haveMc.assign(n, 0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const PointD<D> x = system_.localPosition(dom, int(i));
    if (!(x == c.at[i])) {
      c.at[i] = x;
      c.normal[i] = domain.normal(x);
      c.haveMc[i] = 0;
    }
    if (curv && !c.haveMc[i]) {
      c.mc[i] = domain.curvatureMagnitude(x);
      c.haveMc[i] = 1;
    }
  }
}

template <unsigned D>
void Optimizer<D>::prepareNeighborLists(int dom, const std::vector<double>& expected, DomainCache& c) {
  const int n = int(expected.size());
  const double skin = options_.neighborListSkin;
  // ParticleSystem::neighbors is the grid's Euclidean answer for these (a domain that locates
  // points refines the candidates itself, in the sweep)
  const auto& domain = system_.domain(dom);
  if (!(skin > 0) || !(domain.euclidean() || domain.locatesPoints()) || n < 2) {
    c.lists = false;
    return;
  }
  bool rebuild = !c.lists || int(c.base.size()) != n;
  if (!rebuild) {
    // positions may have been set between runs: displacements from the positions themselves
    for (int i = 0; i < n; ++i) movedTo(i, system_.localPosition(dom, i), c);
    // Keep the lists while few particles are movers or would have to ask the grid.
    int misses = int(c.movers.size());
    for (int i = 0; i < n; ++i)
      if (!c.isMover[std::size_t(i)] &&
          !(expected[std::size_t(i)] + c.disp[std::size_t(i)] + c.moverLimit <= c.listRadius[std::size_t(i)]))
        ++misses;
    rebuild = misses > n / 16;
  }
  if (!rebuild) return;
  c.lists = false;
  c.base.resize(std::size_t(n));
  c.listRadius.resize(std::size_t(n));
  c.disp.assign(std::size_t(n), 0.0);
  c.isMover.assign(std::size_t(n), 0);
  c.movers.clear();
  for (int i = 0; i < n; ++i) c.base[std::size_t(i)] = system_.localPosition(dom, i);
  // The grid never reports a particle at the query's own position: two coincident particles
  // would miss each other once they part, so such a domain keeps asking the grid.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  auto less = [&](int a, int b) {
    const auto &pa = c.base[std::size_t(a)], &pb = c.base[std::size_t(b)];
    return std::lexicographical_compare(pa.data(), pa.data() + D, pb.data(), pb.data() + D);
  };
  std::sort(order.begin(), order.end(), less);
  for (int k = 1; k < n; ++k)
    if (c.base[std::size_t(order[std::size_t(k)])] == c.base[std::size_t(order[std::size_t(k - 1)])]) return;
  // A particle farther than moverLimit from where the lists were built is a mover: every query
  // tests the movers directly, so the others are within moverLimit of their base.
  std::vector<double> sorted = expected;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  c.moverLimit = 0.5 * skin * sorted[std::size_t(n / 2)];
  c.first.assign(1, 0);
  c.candidates.clear();
  std::vector<Neighbor> found;
  for (int i = 0; i < n; ++i) {
    const double R = (1 + skin) * expected[std::size_t(i)];
    c.listRadius[std::size_t(i)] = R * (1 - 1e-9);  // margin for the rounding of the distances
    system_.neighbors(dom, i, R, found);
    for (const auto& f : found) c.candidates.push_back(f.index);
    c.first.push_back(int(c.candidates.size()));
  }
  c.lists = true;
}

template <unsigned D>
void Optimizer<D>::movedTo(int i, const PointD<D>& x, DomainCache& c) {
  if (!c.lists) return;
  const std::size_t k = std::size_t(i);
  c.disp[k] = (x - c.base[k]).norm();
  if (c.isMover[k] || c.disp[k] <= c.moverLimit) return;
  c.isMover[k] = 1;
  c.movers.insert(std::upper_bound(c.movers.begin(), c.movers.end(), i), i);
}

template <unsigned D>
void Optimizer<D>::findNeighbors(int dom, int i, double radius, DomainCache& c, std::vector<Neighbor>& out) {
  const std::size_t k = std::size_t(i);
  // A non-mover j now within `radius` of x_i was within radius + disp_i + moverLimit of base_i.
  if (!c.lists || c.isMover[k] || !(radius + c.disp[k] + c.moverLimit <= c.listRadius[k])) {
    system_.neighbors(dom, i, radius, out);
    return;
  }
  // HashGrid::query's answer: 0 < d2 < r^2, sorted by index (the lists and the movers are).
  out.clear();
  if (!(radius > 0)) return;
  const double r2 = radius * radius;
  const PointD<D> x = system_.localPosition(dom, i);
  auto test = [&](int j) {
    const double d2 = (system_.localPosition(dom, j) - x).squaredNorm();
    if (d2 > 0 && d2 < r2) out.push_back({j, std::sqrt(d2)});
  };
  const int* cand = c.candidates.data() + c.first[k];
  const int* end = c.candidates.data() + c.first[k + 1];
  for (int m : c.movers) {  // merge the movers into the candidates, in index order
    for (; cand != end && *cand < m; ++cand)
      if (!c.isMover[std::size_t(*cand)]) test(*cand);
    if (cand != end && *cand == m) ++cand;
    if (m != i) test(m);
  }
  for (; cand != end; ++cand)
    if (!c.isMover[std::size_t(*cand)]) test(*cand);
}

template <unsigned D>
void Optimizer<D>::sweepShape(int shape, const PhaseSettings& phase, ShapeSlot& slot) {
  using Point = PointD<D>;
  const double factor = options_.timeStepFactor;
  std::vector<Neighbor> found;
  std::vector<SamplingNeighbor<D>> nbs;
  std::vector<Point> virt;
  for (int d = 0; d < system_.domainsPerShape(); ++d) {
    const int dom = system_.domainIndex(shape, d);
    if (system_.isDomainFixed(dom)) continue;
    const auto& domain = system_.domain(dom);
    const bool hasVirtual = domain.hasVirtualParticles();
    const int n = system_.numParticles(d);
    const double rMax = maxRadius(dom), spacing = domain.spacing();
    SurfaceEntropyOptions so = options_.sampling;
    so.maxSigma = rMax / options_.neighborhoodToSigma;
    const SurfaceEntropy<D> entropy(so, &domain);
    const bool curv = phase.curvatureStrength > 0;
    const double lo = state_.curvatureLow[std::size_t(dom)], hi = state_.curvatureHigh[std::size_t(dom)];
    // per-particle normals and curvatures (kept across sweeps, updated when a particle moves)
    DomainCache& cache = cache_[std::size_t(dom)];
    refreshGeometry(dom, curv, cache);
    std::vector<Point>& normals = cache.normal;
    std::vector<double>& mc = cache.mc;
    // Domains whose distance needs located points (geodesic): each particle's key, from its
    // position only (so a resumed run locates exactly as the uninterrupted one).
    const bool keyed = domain.locatesPoints();
    const double range = keyed ? domain.intrinsicRange() : 0.0;
    std::vector<int> keys(keyed ? std::size_t(n) : 0, -1);
    if (keyed)
      for (int i = 0; i < n; ++i) keys[std::size_t(i)] = domain.locateKey(system_.localPosition(dom, i));
    auto& sig = state_.sigma[std::size_t(dom)];
    auto& ts = state_.timeStep[std::size_t(dom)];
    const double maxTime = state_.maxTime[std::size_t(dom)], minTime = state_.minTime[std::size_t(dom)];
    double timeSum = 0;
    int timeCount = 0;
    // the first radius each particle will ask for (the loop below computes the same)
    auto firstRadius = [&](int i, double& sigma0, double& kappaI) {
      kappaI = curv ? curvatureScale(mc[std::size_t(i)], phase.curvatureStrength, lo, hi) : 1.0;
      sigma0 = sig[std::size_t(i)] > 1e-6 ? sig[std::size_t(i)] : 5.0 * spacing / 3.0;
      return std::min(rMax, options_.neighborhoodToSigma * sigma0 / (curv ? kappaI / 1.3 : 1.0));
    };
    cache.expected.resize(std::size_t(n));
    for (int i = 0; i < n; ++i) {
      double s0, k0;
      cache.expected[std::size_t(i)] = firstRadius(i, s0, k0);
    }
    prepareNeighborLists(dom, cache.expected, cache);
    for (int i = 0; i < n; ++i) {
      if (system_.isParticleFixed(dom, i)) continue;
      const Point x = system_.localPosition(dom, i);
      const Point ni = normals[std::size_t(i)];
      double sigma0, kappaI;
      double radius = firstRadius(i, sigma0, kappaI);
      // xKey >= 0: this update uses the domain's intrinsic distance
      int xKey = -1;
      // Geodesic neighbourhoods are cut at the domain's range; a particle with no neighbour within
      // it (early split rounds: few particles) uses Euclidean distances for this update.
      auto collect = [&](double radius) {
        findNeighbors(dom, i, radius, cache, found);
        nbs.clear();
        for (const auto& f : found) {
          SamplingNeighbor<D> nb;
          nb.index = f.index;
          nb.position = system_.localPosition(dom, f.index);
          if (xKey >= 0) {  // refine the Euclidean candidates by the intrinsic distance
            nb.key = keys[std::size_t(f.index)];
            if (domain.distanceSource(x, xKey, nb.position, nb.key, nb.source, nb.sourceNormal)) nb.sourceKey = xKey;
            nb.offset = entropy.offset(x, xKey, nb);
            nb.hasOffset = true;
            if (!(nb.offset.squaredNorm() < radius * radius)) continue;
          }
          nb.weight = angularWeight<D>(ni, normals[std::size_t(f.index)], options_.flatCutoff);
          nb.kappa = curv ? curvatureScale(0.5 * (mc[std::size_t(i)] + mc[std::size_t(f.index)]),
                                           phase.curvatureStrength, lo, hi)
                          : 1.0;
          nbs.push_back(nb);
        }
        if (hasVirtual) {
          domain.virtualParticles(x, radius, virt);
          for (const auto& v : virt) {
            SamplingNeighbor<D> nb;
            nb.position = v;
            nb.weight = options_.virtualParticleWeight;
            nb.kappa = kappaI;
            nbs.push_back(nb);
          }
        }
      };
      auto hasWeight = [&]() {
        for (const auto& nb : nbs)
          if (nb.weight > 0) return true;
        return false;
      };
      auto gather = [&](double radius) {
        xKey = keyed ? keys[std::size_t(i)] : -1;
        if (xKey < 0) return collect(radius);
        collect(std::min(radius, range));
        if (radius > range && !hasWeight()) {
          xKey = -1;
          collect(radius);
        }
      };
      gather(radius);
      while (!hasWeight() && radius < rMax) {
        radius = std::min(rMax, 2 * radius);
        gather(radius);
      }
      if (options_.sigmaRestartNeighbors > 0 && int(found.size()) > options_.sigmaRestartNeighbors) {
        // A kernel far wider than the spacing of its neighbourhood: the likelihood has a second,
        // wide maximum, and Newton warm-started there stays there and widens every iteration
        // (a runaway to a kernel over the whole shape, each update visiting every particle). Start
        // this particle's estimate afresh from its nearest weighted neighbour's distance.
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto& nb : nbs)
          if (nb.weight > 0) nearest = std::min(nearest, nb.kappa * entropy.currentOffset(x, xKey, nb).norm());
        const double restart = std::min(rMax, options_.neighborhoodToSigma * nearest / (curv ? kappaI / 1.3 : 1.0));
        if (nearest > 0 && restart < radius) {
          sigma0 = nearest;
          radius = restart;
          gather(radius);
          while (!hasWeight() && radius < rMax) {
            radius = std::min(rMax, 2 * radius);
            gather(radius);
          }
        }
      }
      double sigma = hasWeight() ? entropy.estimateSigma(x, nbs, sigma0, xKey) : radius / options_.neighborhoodToSigma;
      if (hasWeight() && options_.neighborhoodToSigma * sigma > 1.05 * radius && radius < rMax) {
        radius = std::min(rMax, options_.neighborhoodToSigma * sigma);
        gather(radius);
        sigma = entropy.estimateSigma(x, nbs, sigma, xKey);
      }
      sig[std::size_t(i)] = sigma;
      slot.sigmaSum += sigma;
      ++slot.visited;
      if (xKey >= 0) ++slot.intrinsic;
      const auto ev = entropy.evaluate(x, nbs, sigma, xKey);
      slot.energy += ev.energy;
      const Point gc = corrGradient_[std::size_t(dom)][std::size_t(i)];
      const MatrixD<D>& hc = corrModel_[std::size_t(dom)][std::size_t(i)];
      Point g0 = ev.gradient + phase.weight * gc;
      g0 -= g0.dot(ni) * ni;  // tangent plane
      const double gnorm = g0.norm();
      if (!(gnorm > 0) || !std::isfinite(gnorm)) continue;
      double t = ts[std::size_t(i)];
      bool moved = false;
      Point accepted = x;
      if (options_.sufficientDecrease) {
        // Unit-free backtracking: the step is t * sigma^2 * g (t dimensionless), at most the
        // sampling term's safe step; accepted only with a sufficient decrease of the particle's
        // energy, E(x') - E(x) <= c * g.(x' - x) (Armijo). With c = 1/2 no step goes past the
        // minimum of a quadratic model, so the stiff correspondence pull cannot oscillate.
        const double unit = sigma * sigma;
        if (t * unit * gnorm > ev.maxStep) t = ev.maxStep / (unit * gnorm);
        for (int trial = 0; trial < options_.maxStepTrials; ++trial) {
          const Point step = -t * unit * g0;
          const StepResult<D> res = domain.move(x, step);
          if (res.status == StepStatus::Rejected) {
            ++slot.rejected;
            t *= options_.backtrackFactor;
            continue;
          }
          const Point delta = res.position - x;
          const double e1 = entropy.energy(res.position, nbs, sigma, xKey >= 0 ? domain.locateKey(res.position, xKey) : -1) +
                            phase.weight * (gc.dot(delta) + 0.5 * delta.dot(hc * delta));
          if (e1 - ev.energy <= options_.armijo * g0.dot(delta) && delta.squaredNorm() > 0) {
            accepted = res.position;
            moved = true;
            t = std::min(factor * t, options_.maxTimeStep);
            break;
          }
          t *= options_.backtrackFactor;
        }
        t = std::max(t, options_.minTimeStep);
      } else {
      if (t * gnorm > ev.maxStep) t /= std::pow(factor, std::ceil(std::log(t * gnorm / ev.maxStep) / std::log(factor)));
      for (int trial = 0; trial < options_.maxStepTrials; ++trial) {
        const Point step = -t * g0;
        const StepResult<D> res = domain.move(x, step);
        if (res.status == StepStatus::Rejected) {
          ++slot.rejected;
          if (t > minTime) {
            t /= factor;
            continue;
          }
          break;
        }
        const Point delta = res.position - x;
        const double e1 = entropy.energy(res.position, nbs, sigma, xKey >= 0 ? domain.locateKey(res.position, xKey) : -1) +
                          phase.weight * (gc.dot(delta) + 0.5 * delta.dot(hc * delta));
        if (e1 < ev.energy) {
          accepted = res.position;
          moved = true;
          t = std::min(factor * t, maxTime);
          break;
        }
        if (t > minTime) {
          t /= factor;
          continue;
        }
        accepted = res.position;  // accept anyway (reference behaviour at the minimum step)
        moved = true;
        break;
      }
      }
      ts[std::size_t(i)] = t;
      timeSum += t;
      ++timeCount;
      if (moved) {
        slot.stepSum += (accepted - x).norm();
        ++slot.moved;
        system_.setLocalPosition(dom, i, accepted);
        cache.at[std::size_t(i)] = accepted;
        normals[std::size_t(i)] = domain.normal(accepted);
        cache.haveMc[std::size_t(i)] = curv;
        if (curv) mc[std::size_t(i)] = domain.curvatureMagnitude(accepted);
        movedTo(i, accepted, cache);
        if (keyed) keys[std::size_t(i)] = domain.locateKey(accepted, keys[std::size_t(i)]);
      }
    }
    const double meanTime = std::max(1.0, timeCount ? timeSum / timeCount : 1.0);
    state_.maxTime[std::size_t(dom)] = 1.2 * meanTime;
    state_.minTime[std::size_t(dom)] = 0.9 * meanTime;
  }
}

template <unsigned D>
int Optimizer<D>::run(const PhaseSettings& phase, const Observer& observer) {
  ensureStateSizes();
  int done = 0;
  const int N = system_.numShapes();
  std::vector<ShapeSlot> slots(static_cast<std::size_t>(N));
  while (state_.iteration < phase.iterations) {
    const int t = state_.iteration;
    IterationRecord rec;
    rec.phase = phase.name;
    rec.iteration = t;
    beforeIteration(phase, t, rec);
    std::fill(slots.begin(), slots.end(), ShapeSlot{});
#pragma omp parallel for schedule(dynamic, 1)
    for (int s = 0; s < N; ++s) sweepShape(s, phase, slots[std::size_t(s)]);
    long moved = 0, visited = 0;
    double stepSum = 0, sigmaSum = 0;
    for (const auto& sl : slots) {  // fixed-order reduction
      rec.samplingEnergy += sl.energy;
      stepSum += sl.stepSum;
      sigmaSum += sl.sigmaSum;
      visited += sl.visited;
      moved += sl.moved;
      rec.rejected += sl.rejected;
      rec.intrinsicUpdates += sl.intrinsic;
    }
    rec.updates = visited;
    rec.meanStep = moved ? stepSum / double(moved) : 0.0;
    const double meanSigma = visited ? sigmaSum / double(visited) : 0.0;
    rec.meanSigma = meanSigma;
    // mean move of every free particle (resting ones count 0) relative to the kernel width
    const double relativeMove = meanSigma > 0 ? stepSum / double(visited) / meanSigma : 0.0;
    rec.totalEnergy = rec.samplingEnergy + phase.weight * rec.correspondenceEnergy;
    if (!std::isfinite(rec.totalEnergy)) throw NumericalError(phase.name + " iteration " + std::to_string(t) +
                                                              ": the energy is not finite");
    if (state_.havePreviousEnergy && phase.criterion > 0) {
      const double rel = std::abs(rec.totalEnergy - state_.previousEnergy) /
                         std::max(std::abs(state_.previousEnergy), 1e-300);
      // The sampling energy is scale-free (a spreading pair keeps E_i = -D/2), so an unchanged
      // energy alone does not mean the particles rest: they must also move less than
      // sqrt(criterion) kernel widths per iteration on average.
      const bool still = relativeMove < std::sqrt(phase.criterion);
      state_.saturation = rel < phase.criterion && still ? state_.saturation + 1 : 0;
    }
    state_.previousEnergy = rec.totalEnergy;
    state_.havePreviousEnergy = true;
    rec.converged = state_.saturation > phase.patience;
    ++state_.iteration;
    ++done;
    if (rec.converged) state_.iteration = phase.iterations;
    const bool keepGoing = observer ? observer(rec) : true;
    if (!keepGoing || rec.converged) break;
  }
  return done;
}

template class Optimizer<2>;
template class Optimizer<3>;

}  // namespace pssm
