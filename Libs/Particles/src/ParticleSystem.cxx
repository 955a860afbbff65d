#include "pssm/Particles/ParticleSystem.h"

#include <Eigen/LU>
#include <numeric>
#include <sstream>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

template <unsigned D>
ParticleSystem<D>::ParticleSystem(int numShapes, int domainsPerShape)
    : numShapes_(numShapes), domainsPerShape_(domainsPerShape) {
  if (numShapes < 1 || domainsPerShape < 1)
    throw InvalidArgument("particle system: needs at least one shape and one domain per shape");
  const auto nd = std::size_t(numDomains());
  domains_.resize(nd);
  counts_.assign(std::size_t(domainsPerShape), 0);
  local_.assign(nd, Positions(0, int(D)));
  grids_.assign(nd, HashGrid<D>(1.0));
  fixed_.assign(nd, {});
  domainFixed_.assign(nd, 0);
  procrustes_.assign(std::size_t(numShapes), Transform::Identity());
  prefix_ = procrustes_;
  localToWorld_ = procrustes_;
}

template <unsigned D>
void ParticleSystem<D>::checkDomain(int dom) const {
  if (dom < 0 || dom >= numDomains())
    throw InvalidArgument("particle system: domain " + std::to_string(dom) + " out of range (" +
                          std::to_string(numDomains()) + " domains)");
  if (!domains_[std::size_t(dom)])
    throw InvalidArgument("particle system: domain " + std::to_string(dom) + " has not been set");
}

template <unsigned D>
void ParticleSystem<D>::checkShape(int shape) const {
  if (shape < 0 || shape >= numShapes_)
    throw InvalidArgument("particle system: shape " + std::to_string(shape) + " out of range (" +
                          std::to_string(numShapes_) + " shapes)");
}

template <unsigned D>
void ParticleSystem<D>::checkParticle(int dom, int i) const {
  checkDomain(dom);
  if (i < 0 || i >= counts_[std::size_t(typeOf(dom))])
    throw InvalidArgument("particle system: particle " + std::to_string(i) + " out of range in domain " +
                          std::to_string(dom) + " (" + std::to_string(counts_[std::size_t(typeOf(dom))]) +
                          " particles)");
}

template <unsigned D>
void ParticleSystem<D>::setDomain(int dom, std::shared_ptr<const SurfaceDomain<D>> domain) {
  if (dom < 0 || dom >= numDomains() || !domain)
    throw InvalidArgument("particle system: invalid domain " + std::to_string(dom));
  domains_[std::size_t(dom)] = std::move(domain);
  grids_[std::size_t(dom)] = HashGrid<D>(3.0 * domains_[std::size_t(dom)]->spacing());
  rebuildGrid(dom);
}

template <unsigned D>
const SurfaceDomain<D>& ParticleSystem<D>::domain(int dom) const {
  checkDomain(dom);
  return *domains_[std::size_t(dom)];
}

template <unsigned D>
std::shared_ptr<const SurfaceDomain<D>> ParticleSystem<D>::domainPointer(int dom) const {
  checkDomain(dom);
  return domains_[std::size_t(dom)];
}

template <unsigned D>
int ParticleSystem<D>::particlesPerShape() const {
  return std::accumulate(counts_.begin(), counts_.end(), 0);
}

template <unsigned D>
void ParticleSystem<D>::rebuildGrid(int dom) {
  grids_[std::size_t(dom)].rebuild(local_[std::size_t(dom)]);
}

template <unsigned D>
void ParticleSystem<D>::initializeSingleParticle() {
  for (int dom = 0; dom < numDomains(); ++dom) checkDomain(dom);
  for (int dom = 0; dom < numDomains(); ++dom) {
    auto& P = local_[std::size_t(dom)];
    P.resize(1, int(D));
    P.row(0) = domains_[std::size_t(dom)]->firstParticle().transpose();
    fixed_[std::size_t(dom)].assign(1, 0);
    rebuildGrid(dom);
  }
  counts_.assign(std::size_t(domainsPerShape_), 1);
}

template <unsigned D>
void ParticleSystem<D>::setAllLocalPositions(const std::vector<Positions>& perDomain,
                                             bool project) {
  if (int(perDomain.size()) != numDomains())
    throw InvalidArgument("particle system: " + std::to_string(perDomain.size()) +
                          " point sets for " + std::to_string(numDomains()) + " domains");
  for (int dom = 0; dom < numDomains(); ++dom) checkDomain(dom);
  std::vector<int> counts(std::size_t(domainsPerShape_), -1);
  std::vector<Positions> placed(perDomain.size());
  for (int dom = 0; dom < numDomains(); ++dom) {
    const Positions& P = perDomain[std::size_t(dom)];
    int& n = counts[std::size_t(typeOf(dom))];
    if (n < 0) n = int(P.rows());
    auto where = [&](Eigen::Index i) {
      std::ostringstream os;
      os << "particle system: domain " << dom << " (shape " << shapeOf(dom) << ", domain type "
         << typeOf(dom) << ") particle " << i << " at (" << P.row(i) << ")";
      return os.str();
    };
    if (P.rows() != n)
      throw InvalidArgument("particle system: domain " + std::to_string(dom) + " has " +
                            std::to_string(P.rows()) + " particles, other domains of type " +
                            std::to_string(typeOf(dom)) + " have " + std::to_string(n));
    const SurfaceDomain<D>& domain = *domains_[std::size_t(dom)];
    placed[std::size_t(dom)] = P;
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Point x = P.row(i).transpose();
      if (!x.allFinite()) throw InvalidArgument(where(i) + ": non-finite coordinate");
      if (!project || isDomainFixed(dom)) continue;
      Point y;
      if (!domain.tryProject(x, y))
        throw InvalidArgument(where(i) + ": cannot be projected onto the surface");
      if (!domain.isValid(y))
        throw InvalidArgument(where(i) + ": outside the domain or on the removed side of a constraint");
      placed[std::size_t(dom)].row(i) = y.transpose();
    }
  }
  for (int dom = 0; dom < numDomains(); ++dom) {
    local_[std::size_t(dom)] = std::move(placed[std::size_t(dom)]);
    fixed_[std::size_t(dom)].resize(std::size_t(local_[std::size_t(dom)].rows()), 0);  // existing rows keep theirs
    rebuildGrid(dom);
  }
  counts_ = counts;
}

template <unsigned D>
void ParticleSystem<D>::setLocalPosition(int dom, int i, const Point& x) {
  checkParticle(dom, i);
  local_[std::size_t(dom)].row(i) = x.transpose();
  grids_[std::size_t(dom)].update(i, x);
}

template <unsigned D>
PointD<D> ParticleSystem<D>::worldPosition(int dom, int i) const {
  return applyTransform<D>(localToWorld_[std::size_t(shapeOf(dom))], localPosition(dom, i));
}

template <unsigned D>
PositionsD<D> ParticleSystem<D>::worldPositions(int dom) const {
  const Transform& T = localToWorld_[std::size_t(shapeOf(dom))];
  Positions W = local_[std::size_t(dom)] * T.template topLeftCorner<int(D), int(D)>().transpose();
  W.rowwise() += T.template topRightCorner<int(D), 1>().transpose();
  return W;
}

template <unsigned D>
void ParticleSystem<D>::setParticleFixed(int dom, int i, bool fixed) {
  if (dom < 0 || dom >= numDomains())
    throw InvalidArgument("particle system: fixed particle's domain " + std::to_string(dom) + " out of range (" +
                          std::to_string(numDomains()) + " domains)");
  auto& f = fixed_[std::size_t(dom)];
  if (i < 0 || std::size_t(i) >= f.size())
    throw InvalidArgument("particle system: fixed particle " + std::to_string(i) +
                          " out of range in domain " + std::to_string(dom) + " (" +
                          std::to_string(f.size()) + " particles)");
  f[std::size_t(i)] = fixed ? 1 : 0;
}

template <unsigned D>
bool ParticleSystem<D>::isParticleFixed(int dom, int i) const {
  return isDomainFixed(dom) || fixed_[std::size_t(dom)][std::size_t(i)] != 0;
}

template <unsigned D>
void ParticleSystem<D>::setDomainFixed(int dom, bool fixed) {
  if (dom < 0 || dom >= numDomains())
    throw InvalidArgument("particle system: fixed domain " + std::to_string(dom) +
                          " out of range (" + std::to_string(numDomains()) + " domains)");
  domainFixed_[std::size_t(dom)] = fixed ? 1 : 0;
}

template <unsigned D>
void ParticleSystem<D>::setProcrustesTransform(int shape, const Transform& T) {
  checkShape(shape);
  procrustes_[std::size_t(shape)] = T;
  localToWorld_[std::size_t(shape)] = T * prefix_[std::size_t(shape)];
}

template <unsigned D>
void ParticleSystem<D>::setPrefixTransform(int shape, const Transform& T) {
  checkShape(shape);
  prefix_[std::size_t(shape)] = T;
  localToWorld_[std::size_t(shape)] = procrustes_[std::size_t(shape)] * T;
}

template <unsigned D>
TransformD<D> ParticleSystem<D>::localToWorld(int shape) const {
  checkShape(shape);
  return localToWorld_[std::size_t(shape)];
}

template <unsigned D>
PointD<D> ParticleSystem<D>::worldGradientToLocal(int shape, const Point& g) const {
  return localToWorld_[std::size_t(shape)].template topLeftCorner<int(D), int(D)>().transpose() * g;
}

template <unsigned D>
ProcrustesStatus ParticleSystem<D>::alignProcrustes(const ProcrustesOptions& options) {
  const int n = particlesPerShape();
  if (n < std::max(options.minimumPoints, 1)) return {};
  std::vector<PointMatrix> shapes(std::size_t(numShapes_), PointMatrix(n, int(D)));
  for (int s = 0; s < numShapes_; ++s) {
    int row = 0;
    for (int d = 0; d < domainsPerShape_; ++d) {
      const int dom = domainIndex(s, d);
      const Transform& P = prefix_[std::size_t(s)];
      const auto& L = local_[std::size_t(dom)];
      for (Eigen::Index i = 0; i < L.rows(); ++i, ++row)
        shapes[std::size_t(s)].row(row) = applyTransform<D>(P, L.row(i).transpose()).transpose();
    }
  }
  const ProcrustesResult r = generalizedProcrustes(shapes, options);
  for (int s = 0; s < numShapes_; ++s)
    setProcrustesTransform(s, Transform(r.transforms[std::size_t(s)].homogeneous()));
  ProcrustesStatus st;
  st.aligned = true;
  st.converged = r.converged;
  st.iterations = r.iterations;
  return st;
}

template <unsigned D>
void ParticleSystem<D>::neighbors(int dom, int i, double radius, std::vector<Neighbor>& out) const {
  checkParticle(dom, i);
  grids_[std::size_t(dom)].query(localPosition(dom, i), radius, i, out);
  const auto& domain = *domains_[std::size_t(dom)];
  if (!domain.euclidean() && !domain.locatesPoints()) domain.refineNeighbors(localPosition(dom, i), radius, local_[std::size_t(dom)], out);
}

template <unsigned D>
void ParticleSystem<D>::neighbors(int dom, int i, double radius, std::vector<Neighbor>& out) {
  checkParticle(dom, i);
  grids_[std::size_t(dom)].queryAdapting(localPosition(dom, i), radius, i, out);
  const auto& domain = *domains_[std::size_t(dom)];
  if (!domain.euclidean() && !domain.locatesPoints()) domain.refineNeighbors(localPosition(dom, i), radius, local_[std::size_t(dom)], out);
}

template <unsigned D>
int ParticleSystem<D>::shapeRowOffset(int d) const {
  int off = 0;
  for (int k = 0; k < d; ++k) off += int(D) * counts_[std::size_t(k)];
  return off;
}

template <unsigned D>
Matrix ParticleSystem<D>::shapeMatrix() const {
  Matrix Y(static_cast<int>(D) * particlesPerShape(), numShapes_);
  for (int s = 0; s < numShapes_; ++s)
    for (int d = 0; d < domainsPerShape_; ++d) {
      const int dom = domainIndex(s, d);
      const Positions W = worldPositions(dom);
      Y.block(shapeRowOffset(d), s, W.size(), 1) =
          Eigen::Map<const Vector>(W.data(), W.size());  // row-major rows: x0 y0 z0 x1 ...
    }
  return Y;
}

template <unsigned D>
Matrix ParticleSystem<D>::localShapeMatrix(bool withPrefix) const {
  Matrix Y(static_cast<int>(D) * particlesPerShape(), numShapes_);
  for (int s = 0; s < numShapes_; ++s)
    for (int d = 0; d < domainsPerShape_; ++d) {
      const int dom = domainIndex(s, d);
      Positions L = local_[std::size_t(dom)];
      if (withPrefix) {
        const Transform& P = prefix_[std::size_t(s)];
        L = L * P.template topLeftCorner<int(D), int(D)>().transpose();
        L.rowwise() += P.template topRightCorner<int(D), 1>().transpose();
      }
      Y.block(shapeRowOffset(d), s, L.size(), 1) = Eigen::Map<const Vector>(L.data(), L.size());
    }
  return Y;
}

template class ParticleSystem<2>;
template class ParticleSystem<3>;

}  // namespace pssm
