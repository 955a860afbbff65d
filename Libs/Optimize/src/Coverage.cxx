#include "pssm/Optimize/Coverage.h"

#include "PointGrid.h"
#include "pssm/Common/Exceptions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <unordered_map>

namespace pssm {


template <unsigned D>
DomainCoverage coverageOf(const PositionsD<D>& particles, const std::vector<PointD<D>>& samples) {
  DomainCoverage out;
  out.samples = samples.size();
  const Eigen::Index n = particles.rows();
  if (n < 2 || samples.empty()) return out;
  PointD<D> lo = particles.colwise().minCoeff().transpose(), hi = particles.colwise().maxCoeff().transpose();
  for (const auto& q : samples) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double extent = std::max((hi - lo).maxCoeff(), 1e-12);
  // about one particle per cell on a surface of that extent
  const double cell = extent / std::max(1.0, std::pow(double(n), 1.0 / double(D - 1)));
  detail::PointGrid<D> grid(particles, cell, extent);
  double sum = 0;
  for (Eigen::Index i = 0; i < n; ++i) sum += grid.nearest(particles.row(i).transpose(), int(i)).first;
  out.spacing = sum / double(n);
  for (const auto& q : samples) out.gap = std::max(out.gap, grid.nearest(q).first);
  out.coverage = out.spacing > 0 ? out.gap / out.spacing : 0;
  return out;
}

template <unsigned D>
CoverageReport measureCoverage(const ParticleSystem<D>& system, const std::vector<std::vector<PointD<D>>>& samples) {
  CoverageReport rep;
  const int nd = system.numDomains();
  if (int(samples.size()) != nd)
    throw InvalidArgument("coverage: " + std::to_string(samples.size()) + " sample sets for " + std::to_string(nd) +
                          " domains");
  rep.domains.resize(std::size_t(nd));
#pragma omp parallel for schedule(dynamic, 1)
  for (int dom = 0; dom < nd; ++dom)
    rep.domains[std::size_t(dom)] = coverageOf<D>(system.localPositions(dom), samples[std::size_t(dom)]);
  double sum = 0;
  for (int dom = 0; dom < nd; ++dom) {
    const double c = rep.domains[std::size_t(dom)].coverage;
    sum += c;
    if (rep.worstDomain < 0 || c > rep.worst) rep.worst = c, rep.worstDomain = dom;
  }
  rep.mean = nd ? sum / nd : 0;
  return rep;
}

template <unsigned D>
CoverageReport measureCoverage(const ParticleSystem<D>& system, std::size_t maxSamples) {
  std::vector<std::vector<PointD<D>>> samples(static_cast<std::size_t>(system.numDomains()));
#pragma omp parallel for schedule(dynamic, 1)
  for (int dom = 0; dom < system.numDomains(); ++dom)
    samples[std::size_t(dom)] = system.domain(dom).surfaceSamples(maxSamples);
  return measureCoverage<D>(system, samples);
}

template DomainCoverage coverageOf<2>(const PositionsD<2>&, const std::vector<PointD<2>>&);
template DomainCoverage coverageOf<3>(const PositionsD<3>&, const std::vector<PointD<3>>&);
template CoverageReport measureCoverage<2>(const ParticleSystem<2>&, std::size_t);
template CoverageReport measureCoverage<3>(const ParticleSystem<3>&, std::size_t);
template CoverageReport measureCoverage<2>(const ParticleSystem<2>&, const std::vector<std::vector<PointD<2>>>&);
template CoverageReport measureCoverage<3>(const ParticleSystem<3>&, const std::vector<std::vector<PointD<3>>>&);

}  // namespace pssm
