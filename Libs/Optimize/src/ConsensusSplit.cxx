#include "pssm/Optimize/ConsensusSplit.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "PointGrid.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
/// v made tangent to the unit normal n and normalized; any unit tangent when v is along n.
template <unsigned D>
PointD<D> tangentPart(const PointD<D>& v, const PointD<D>& n) {
  PointD<D> t = v - v.dot(n) * n;
  if (t.norm() < 1e-9) {
    PointD<D> e = PointD<D>::Zero();
    Eigen::Index k;
    n.cwiseAbs().minCoeff(&k);
    e[k] = 1;
    t = e - e.dot(n) * n;
  }
  return t.normalized();
}
}  // namespace

template <unsigned D>
SplitReport consensusSplit(ParticleSystem<D>& system, int d, int count, std::uint64_t seed, double offsetFactor) {
  const int n = system.numParticles(d), N = system.numShapes();
  if (count < 1 || count > n)
    throw InvalidArgument("split: cannot split " + std::to_string(count) + " of " + std::to_string(n) + " particles");
  std::vector<MatrixD<D>> rot(static_cast<std::size_t>(N));
  for (int s = 0; s < N; ++s) rot[std::size_t(s)] = similarityRotation<D>(system.localToWorld(s).template topLeftCorner<int(D), int(D)>());
  std::vector<PositionsD<D>> all(static_cast<std::size_t>(system.numDomains()));
  for (int dom = 0; dom < system.numDomains(); ++dom) all[std::size_t(dom)] = system.localPositions(dom);
  SplitReport report;
  report.added = count;
  for (int s = 0; s < N; ++s) all[std::size_t(system.domainIndex(s, d))].conservativeResize(n + count, Eigen::NoChange);
  for (int j = 0; j < count; ++j) {
    PointD<D> meanNormal = PointD<D>::Zero();
    for (int s = 0; s < N; ++s) {
      const int dom = system.domainIndex(s, d);
      meanNormal += rot[std::size_t(s)] * system.domain(dom).normal(system.localPosition(dom, j));
    }
    const PointD<D> random = ParticleSystem<D>::splitDirection(seed, d, n + j);
    const PointD<D> worldTangent =
        meanNormal.norm() > 1e-9 ? tangentPart<D>(random, meanNormal.normalized()) : random.normalized();
    for (int s = 0; s < N; ++s) {
      const int dom = system.domainIndex(s, d);
      const auto& domain = system.domain(dom);
      const PointD<D> parent = system.localPosition(dom, j);
      const PointD<D> t = tangentPart<D>(rot[std::size_t(s)].transpose() * worldTangent, domain.normal(parent));
      const double eps = offsetFactor * domain.spacing();
      PointD<D> child = parent + eps * t;
      if (!system.isDomainFixed(dom)) {
        int used = -1;
        for (int k = 0; k < 12 && used < 0; ++k) {
          const double off = (k < 6 ? eps : -eps) * std::ldexp(1.0, -(k % 6));
          PointD<D> y;
          if (domain.tryProject(parent + off * t, y) && domain.isValid(y) && y != parent) {
            child = y;
            used = k;
          }
        }
        if (used < 0) child = domain.move(parent, eps * t).position;
        if (used != 0) ++report.fallbacks;
      }
      all[std::size_t(dom)].row(n + j) = child.transpose();
    }
  }
  system.setAllLocalPositions(all, /*project=*/false);  // children are projected above
  return report;
}

template <unsigned D>
SplitReport coverageSplit(ParticleSystem<D>& system, int d, int count, const std::vector<std::vector<PointD<D>>>& samples) {
  const int n = system.numParticles(d), N = system.numShapes();
  if (count < 1) throw InvalidArgument("split: cannot add " + std::to_string(count) + " particles");
  if (int(samples.size()) != system.numDomains())
    throw InvalidArgument("coverage split: " + std::to_string(samples.size()) + " sample sets for " +
                          std::to_string(system.numDomains()) + " domains");
  for (int s = 0; s < N; ++s)
    if (samples[std::size_t(system.domainIndex(s, d))].empty())
      throw InvalidArgument("coverage split: shape " + std::to_string(s) + " has no surface samples");
  const int dom0 = system.domainIndex(0, d);
  const auto& q0 = samples[std::size_t(dom0)];
  // distance of every shape-0 sample to its nearest particle, updated as particles are added
  std::vector<double> gap(q0.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < q0.size(); ++k)
    for (int i = 0; i < n; ++i) gap[k] = std::min(gap[k], (q0[k] - system.localPosition(dom0, i)).norm());
  std::vector<PositionsD<D>> all(static_cast<std::size_t>(system.numDomains()));
  for (int dom = 0; dom < system.numDomains(); ++dom) all[std::size_t(dom)] = system.localPositions(dom);
  for (int s = 0; s < N; ++s) all[std::size_t(system.domainIndex(s, d))].conservativeResize(n + count, Eigen::NoChange);
  std::vector<TransformD<D>> toWorld(static_cast<std::size_t>(N)), toLocal(static_cast<std::size_t>(N));
  for (int s = 0; s < N; ++s) {
    toWorld[std::size_t(s)] = system.localToWorld(s);
    toLocal[std::size_t(s)] = toWorld[std::size_t(s)].inverse();
  }
  std::vector<std::unique_ptr<detail::SampleIndex<D>>> index(static_cast<std::size_t>(N));  // shape 0 unused
  for (int s = 1; s < N; ++s)
    index[std::size_t(s)] = std::make_unique<detail::SampleIndex<D>>(samples[std::size_t(system.domainIndex(s, d))]);
  SplitReport report;
  report.added = count;
  for (int j = 0; j < count; ++j) {
    const std::size_t far = std::size_t(std::max_element(gap.begin(), gap.end()) - gap.begin());
    const PointD<D> p0 = q0[far];
    const PointD<D> w = applyTransform<D>(toWorld[0], p0);
    all[std::size_t(dom0)].row(n + j) = p0.transpose();
    for (int s = 1; s < N; ++s) {
      const int dom = system.domainIndex(s, d);
      const PointD<D> target = applyTransform<D>(toLocal[std::size_t(s)], w);
      const detail::SampleIndex<D>& q = *index[std::size_t(s)];
      all[std::size_t(dom)].row(n + j) = q.points.row(q.nearest(target)).transpose();
    }
    for (std::size_t k = 0; k < q0.size(); ++k) gap[k] = std::min(gap[k], (q0[k] - p0).norm());
  }
  system.setAllLocalPositions(all, /*project=*/false);  // samples lie on the surface
  return report;
}

template SplitReport coverageSplit<2>(ParticleSystem<2>&, int, int, const std::vector<std::vector<PointD<2>>>&);
template SplitReport coverageSplit<3>(ParticleSystem<3>&, int, int, const std::vector<std::vector<PointD<3>>>&);
template SplitReport consensusSplit<2>(ParticleSystem<2>&, int, int, std::uint64_t, double);
template SplitReport consensusSplit<3>(ParticleSystem<3>&, int, int, std::uint64_t, double);

}  // namespace pssm
