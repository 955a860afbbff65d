#pragma once
// Splitting with a direction shared in world space (docs/algorithms/optimizer.md). The plain
// split (ParticleSystem::split) offsets child n+j along the tangential part of the same random
// vector on every shape; where the parent's normal differs between shapes (a rounded corner,
// a bump), that tangential part can point the other way along the surface on some shapes, and
// the resulting swap is never undone (the reference system's known failure, notes §8). Here the
// random vector is first made tangent to the parent's MEAN world normal over the shapes, then
// mapped into each shape's local frame and made tangent there: the child goes to the same side
// of its parent on every shape unless a shape's normal is more than 90° from the mean.
#include <cstdint>
#include <vector>

#include "pssm/Particles/ParticleSystem.h"

namespace pssm {

/// Split the first `count` particles of every domain of type d (parent j -> child n + j) at
/// offsetFactor * spacing from the parent, then projected; invalid positions (constraints,
/// bounds) fall back to the opposite side and halved offsets (counted). Fixed domains get the
/// unprojected offset. Uses ParticleSystem::splitDirection(seed, d, n + j) for the random vectors.
template <unsigned D>
SplitReport consensusSplit(ParticleSystem<D>& system, int d, int count, std::uint64_t seed, double offsetFactor = 1.0);

/// Coverage split (`split_placement` 1): `count` new particles for domain type d, appended, each
/// at the surface sample of shape 0 farthest from every particle placed so far (greedy
/// farthest-point insertion, so a round fills the largest holes first), and on every other shape
/// at its surface sample nearest to that point's world image (localToWorld of both shapes).
/// samples: per domain (system.domainIndex order), valid surface points in local coordinates.
template <unsigned D>
SplitReport coverageSplit(ParticleSystem<D>& system, int d, int count,
                          const std::vector<std::vector<PointD<D>>>& samples);

extern template SplitReport coverageSplit<2>(ParticleSystem<2>&, int, int, const std::vector<std::vector<PointD<2>>>&);
extern template SplitReport coverageSplit<3>(ParticleSystem<3>&, int, int, const std::vector<std::vector<PointD<3>>>&);
extern template SplitReport consensusSplit<2>(ParticleSystem<2>&, int, int, std::uint64_t, double);
extern template SplitReport consensusSplit<3>(ParticleSystem<3>&, int, int, std::uint64_t, double);

}  // namespace pssm
