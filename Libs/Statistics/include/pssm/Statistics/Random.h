#pragma once
// Deterministic random numbers for the statistics code: std::mt19937_64 (whose output sequence
// the C++ standard fixes) with our own transforms, because std::uniform_int_distribution,
// std::normal_distribution and std::shuffle differ between standard libraries.
#include <cstdint>
#include <random>
#include <vector>

namespace pssm {

class Random {
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// The raw 64-bit engine output.
  std::uint64_t next() { return engine_(); }
  /// Uniform on [0, 1): the top 53 bits of one draw.
  double uniform01() { return double(next() >> 11) * 0x1.0p-53; }
  /// Uniform integer on [0, n), n >= 1, without modulo bias (rejection of the short last block).
  std::uint64_t uniformInt(std::uint64_t n);
  /// Standard normal by the Box-Muller transform; the second value of each pair is kept for
  /// the next call.
  double normal();
  /// Fisher-Yates shuffle of v in place (from the last element down).
  template <typename T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) {
      const std::size_t j = std::size_t(uniformInt(i));
      std::swap(v[i - 1], v[j]);
    }
  }
  /// A uniformly random permutation of 0..n-1.
  std::vector<int> permutation(int n);

private:
  std::mt19937_64 engine_;
  bool haveSpare_ = false;
  double spare_ = 0;
};

/// A seed for stream `index` derived from `seed` (SplitMix64 finaliser): lets permutation k be
/// drawn independently of the order or thread in which permutations are evaluated.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace pssm
