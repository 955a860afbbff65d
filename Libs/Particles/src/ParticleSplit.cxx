// Split directions of ParticleSystem: the random unit vectors the consensus split
// (pssm/Optimize/ConsensusSplit.h) turns into child offsets.
#include <cmath>
#include <random>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Particles/ParticleSystem.h"

namespace pssm {
namespace {

std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Uniform in (0, 1] from 53 random bits (never 0, so log() is finite).
double uniformOpen(std::mt19937_64& rng) {
  return (double(rng() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

}  // namespace

template <unsigned D>
PointD<D> ParticleSystem<D>::splitDirection(std::uint64_t seed, int d, int newIndex) {
  std::mt19937_64 rng(splitmix(splitmix(seed) ^ splitmix(std::uint64_t(d) + 0x51ed27f1ULL) ^
                               splitmix(std::uint64_t(newIndex) << 20)));
  Point v;
  for (unsigned a = 0; a < D; a += 2) {  // Box-Muller pairs
    const double r = std::sqrt(-2.0 * std::log(uniformOpen(rng)));
    const double phi = 2.0 * M_PI * uniformOpen(rng);
    v(a) = r * std::cos(phi);
    if (a + 1 < D) v(a + 1) = r * std::sin(phi);
  }
  const double len = v.norm();
  return len > 0 ? Point(v / len) : Point(Point::UnitX());
}

template PointD<2> ParticleSystem<2>::splitDirection(std::uint64_t, int, int);
template PointD<3> ParticleSystem<3>::splitDirection(std::uint64_t, int, int);

}  // namespace pssm
