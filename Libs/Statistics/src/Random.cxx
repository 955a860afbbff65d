#include "pssm/Statistics/Random.h"

#include <cmath>
#include <numeric>

namespace pssm {

std::uint64_t Random::uniformInt(std::uint64_t n) {
  // Accept r only below the largest multiple of n representable in 64 bits.
  const std::uint64_t limit = (~std::uint64_t(0)) - ((~std::uint64_t(0)) % n + 1) % n;
  std::uint64_t r = next();
  while (r > limit) r = next();
  return r % n;
}

double Random::normal() {
  if (haveSpare_) {
    haveSpare_ = false;
    return spare_;
  }
  // u1 in (0, 1] so that log(u1) is finite.
  const double u1 = 1.0 - uniform01();
  const double u2 = uniform01();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * 3.14159265358979323846 * u2;
  spare_ = radius * std::sin(angle);
  haveSpare_ = true;
  return radius * std::cos(angle);
}

std::vector<int> Random::permutation(int n) {
  std::vector<int> p(std::size_t(n > 0 ? n : 0));
  std::iota(p.begin(), p.end(), 0);
  shuffle(p);
  return p;
}

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace pssm
