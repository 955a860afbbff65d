#pragma once
// Particles of an ensemble: numShapes() shapes, each with domainsPerShape() domains (e.g. the
// cerebellum and two hemispheres); domain index dom = shape * domainsPerShape() + d, where
// d = dom % domainsPerShape() is the domain type. All domains of one type hold the same number of
// particles (particle i of type d corresponds across shapes).
//
// Coordinates: local = the domain's own coordinates (the DT's physical space);
// world = T_shape * prefix_shape * local, with T the Procrustes transform and prefix a fixed
// per-shape transform (e.g. from grooming). One Procrustes transform per shape, estimated from
// all its domains together (the relative pose of anatomies within a shape is kept).
//
// Thread safety: methods touching one shape (positions, neighbours of its domains, its
// transforms) may run concurrently for different shapes; split, Procrustes, setDomain and
// shapeMatrix are whole-ensemble operations.
#include <cstdint>
#include <memory>
#include <vector>

#include "pssm/Alignment/Procrustes.h"
#include "pssm/Particles/Neighborhood.h"
#include "pssm/Particles/SurfaceDomain.h"

namespace pssm {

/// What a split round did (pssm/Optimize/ConsensusSplit.h: consensus and coverage splits).
struct SplitReport {
  int added = 0;      ///< particles added per domain of the type
  int fallbacks = 0;  ///< new particles (over all shapes) that needed a fallback placement
};

/// What alignProcrustes did.
struct ProcrustesStatus {
  bool aligned = false;    ///< false: too few particles, nothing changed
  bool converged = false;  ///< the generalized Procrustes iteration met its tolerance
  int iterations = 0;
  explicit operator bool() const { return aligned; }
};

template <unsigned D>
class ParticleSystem {
public:
  using Point = PointD<D>;
  using Positions = PositionsD<D>;
  using Transform = TransformD<D>;

  /// numShapes >= 1, domainsPerShape >= 1 (InvalidArgument otherwise). Domains must be set with
  /// setDomain before particles are placed.
  ParticleSystem(int numShapes, int domainsPerShape);

  int numShapes() const { return numShapes_; }
  int domainsPerShape() const { return domainsPerShape_; }
  int numDomains() const { return numShapes_ * domainsPerShape_; }
  int domainIndex(int shape, int d) const { return shape * domainsPerShape_ + d; }
  int shapeOf(int dom) const { return dom / domainsPerShape_; }
  int typeOf(int dom) const { return dom % domainsPerShape_; }

  void setDomain(int dom, std::shared_ptr<const SurfaceDomain<D>> domain);
  const SurfaceDomain<D>& domain(int dom) const;
  std::shared_ptr<const SurfaceDomain<D>> domainPointer(int dom) const;

  // ---- particles ------------------------------------------------------------------------
  /// Particles per domain of type d (the same on every shape).
  int numParticles(int d) const { return counts_[std::size_t(d)]; }
  /// Sum over domain types: the particles of one shape.
  int particlesPerShape() const;

  /// One particle per domain at domain(dom).firstParticle() (replaces any existing particles).
  void initializeSingleParticle();
  /// Set every domain's local positions: perDomain[dom] is n_d x D, the same n_d for every
  /// domain of a type. With `project`, points are projected onto their domain (a point already
  /// within the projection tolerance is kept bit-for-bit) unless the domain is fixed, and must
  /// then be valid. Throws InvalidArgument naming the domain and particle for a count mismatch,
  /// a non-finite point, a failed projection or an invalid point. Particles that existed keep their
  /// fixed flag (rows beyond the old count start free), as the splits do.
  void setAllLocalPositions(const std::vector<Positions>& perDomain, bool project = true);

  const Positions& localPositions(int dom) const { return local_[std::size_t(dom)]; }
  Point localPosition(int dom, int i) const { return local_[std::size_t(dom)].row(i).transpose(); }
  /// Move particle i of domain dom (also updates the neighbourhood). No projection here.
  /// InvalidArgument for an index out of range (as every index-taking method but the inline
  /// localPosition/numParticles accessors).
  void setLocalPosition(int dom, int i, const Point& x);

  Point worldPosition(int dom, int i) const;
  Positions worldPositions(int dom) const;

  // ---- fixed particles and domains --------------------------------------------------------
  void setParticleFixed(int dom, int i, bool fixed);
  bool isParticleFixed(int dom, int i) const;
  void setDomainFixed(int dom, bool fixed);
  bool isDomainFixed(int dom) const { return domainFixed_[std::size_t(dom)] != 0; }

  // ---- transforms ------------------------------------------------------------------------
  const Transform& procrustesTransform(int shape) const { return procrustes_[std::size_t(shape)]; }
  void setProcrustesTransform(int shape, const Transform& T);
  const Transform& prefixTransform(int shape) const { return prefix_[std::size_t(shape)]; }
  void setPrefixTransform(int shape, const Transform& T);
  /// T * prefix: local -> world.
  Transform localToWorld(int shape) const;
  /// A world-space gradient g of an energy, pulled back to local coordinates by the chain rule:
  /// A^T g, A = linear part of localToWorld(shape).
  Point worldGradientToLocal(int shape, const Point& g) const;

  /// Generalized Procrustes over shapes on prefix * local (all domains of a shape concatenated);
  /// sets every shape's Procrustes transform. Returns false and changes nothing when a shape has
  /// fewer than options.minimumPoints particles.
  ProcrustesStatus alignProcrustes(const ProcrustesOptions& options);

  // ---- neighbourhoods ----------------------------------------------------------------------
  /// Particles of domain dom within `radius` of particle i (excluding i), sorted by index, in the
  /// domain's distance (SurfaceDomain::refineNeighbors; Euclidean by default). A domain that
  /// locatesPoints() gets the Euclidean candidates (a superset: intrinsic >= Euclidean); the
  /// caller refines them with located keys (the optimizer does).
  void neighbors(int dom, int i, double radius, std::vector<Neighbor>& out) const;
  /// Same answer; the non-const overload also tunes the domain's grid cell size to the radii
  /// asked for (HashGrid::queryAdapting), so the optimizer never has to. Safe concurrently for
  /// different shapes (each domain has its own grid), like setLocalPosition.
  void neighbors(int dom, int i, double radius, std::vector<Neighbor>& out);
  const HashGrid<D>& grid(int dom) const { return grids_[std::size_t(dom)]; }

  // ---- splitting ---------------------------------------------------------------------------
  /// Unit direction for new particle `newIndex` of domain type d: a fresh std::mt19937_64 seeded
  /// from (seed, d, newIndex), D Box-Muller normals, normalized. Deterministic everywhere.
  static Point splitDirection(std::uint64_t seed, int d, int newIndex);

  // ---- shape space -------------------------------------------------------------------------
  /// Rows of one shape vector: for d = 0..dps-1, particle i, coordinate k at
  /// shapeRowOffset(d) + D*i + k. Total rows D * particlesPerShape().
  int shapeRowOffset(int d) const;
  /// World coordinates, (D * particlesPerShape()) x numShapes(), one column per shape.
  Matrix shapeMatrix() const;
  /// Same with local (or prefix*local when `withPrefix`) coordinates.
  Matrix localShapeMatrix(bool withPrefix = false) const;

private:
  void rebuildGrid(int dom);
  void checkDomain(int dom) const;
  void checkShape(int shape) const;
  void checkParticle(int dom, int i) const;

  int numShapes_;
  int domainsPerShape_;
  std::vector<std::shared_ptr<const SurfaceDomain<D>>> domains_;
  std::vector<int> counts_;                        // per domain type
  std::vector<Positions> local_;                   // per domain
  std::vector<HashGrid<D>> grids_;                 // per domain
  std::vector<std::vector<unsigned char>> fixed_;  // per domain, per particle
  std::vector<unsigned char> domainFixed_;         // per domain
  std::vector<Transform> procrustes_, prefix_;     // per shape
  std::vector<Transform> localToWorld_;            // per shape: procrustes * prefix
};

extern template class ParticleSystem<2>;
extern template class ParticleSystem<3>;

}  // namespace pssm
