#pragma once
// How completely the particles cover each surface (issue 9; docs/algorithms/optimizer.md,
// "Coverage"). For a domain with particles p_1..p_n and surface samples q (the domain's
// surfaceSamples): spacing = mean over particles of the distance to the nearest other particle;
// gap = max over samples of the distance to the nearest particle; coverage = gap / spacing.
// Evenly spread particles give about 0.6-1 (half a spacing to a cell corner, plus the sample
// discretization); a particle-free region of diameter L gives about L / (2 spacing). Euclidean.
#include <vector>

#include "pssm/Particles/ParticleSystem.h"

namespace pssm {

struct DomainCoverage {
  double spacing = 0;   ///< mean nearest-neighbour distance of the particles
  double gap = 0;       ///< largest distance from a surface sample to its nearest particle
  double coverage = 0;  ///< gap / spacing (0 with fewer than 2 particles)
  std::size_t samples = 0;
};

struct CoverageReport {
  std::vector<DomainCoverage> domains;  ///< per domain, in domain order
  double worst = 0;                     ///< max coverage over domains
  double mean = 0;                      ///< mean coverage over domains
  int worstDomain = -1;
};

/// Largest distance from a point of `samples` to its nearest point of `particles`, and the
/// particles' mean nearest-neighbour distance (uniform grid, exact; deterministic).
template <unsigned D>
DomainCoverage coverageOf(const PositionsD<D>& particles, const std::vector<PointD<D>>& samples);

/// Coverage of every domain of the system (parallel over domains, deterministic), using at most
/// maxSamples surface samples per domain.
template <unsigned D>
CoverageReport measureCoverage(const ParticleSystem<D>& system, std::size_t maxSamples = 20000);
/// The same with samples given per domain (domainIndex order), e.g. kept across phases.
template <unsigned D>
CoverageReport measureCoverage(const ParticleSystem<D>& system, const std::vector<std::vector<PointD<D>>>& samples);

}  // namespace pssm
