#pragma once
// All vertex pairs within d_max, as the dissertation's sparse symmetric fixed-point
// List-of-Lists matrix (Chapter 5), packed: row i holds only the pairs (i, j) with j < i, so
// each pair is stored once (symmetric by construction; its value comes from the FIM run whose
// source is max(i, j)). A row is a run of 16-bit words: per entry the column as a delta from the
// previous column (descending from i; one word, or 0xFFFF plus two words when >= 0xFFFF) and
// the distance as 16-bit fixed point q = round(d / d_max * 65535). Rows are addressed by 64-bit
// offsets. Typical cost: 4 bytes per stored pair plus the row offsets.
#include <cstdint>
#include <limits>
#include <vector>

#include "pssm/Mesh/MeshFIM.h"

namespace pssm {

class GeodesicTable {
public:
  /// One FIM per vertex (point source, stop distance d_max), in parallel over sources with
  /// per-thread workspaces and sparse resets: Theta(N K) work. Deterministic for any thread count.
  static GeodesicTable build(const MeshFIM& fim, double maxDistance, const FimOptions& options = {});

  int numVertices() const { return static_cast<int>(rowStart_.size()) - 1; }
  /// Rows whose FIM run stopped at FimOptions::maxSweeps before converging (0 for a good table).
  int unconvergedRows() const { return unconvergedRows_; }
  bool converged() const { return unconvergedRows_ == 0; }
  double maxDistance() const { return maxDistance_; }

  /// D(i, j): 0 when i == j, +infinity when the pair is farther than d_max (not stored).
  /// Throws InvalidArgument when an index is out of range.
  double distance(int i, int j) const;
  /// Visit (j, d) for every stored j < i of row i, in descending j.
  template <class Visit>
  void forEachInRow(int i, Visit&& visit) const {
    const uint16_t* w = words_.data() + rowStart_[i];
    const uint16_t* end = words_.data() + rowStart_[i + 1];
    int col = i;
    while (w < end) {
      col -= decodeDelta(w);
      visit(col, decode(*w++));
    }
  }

  size_t numStoredPairs() const { return numPairs_; }
  /// Bytes of the packed rows plus the row offsets.
  size_t memoryBytes() const { return words_.size() * sizeof(uint16_t) + rowStart_.size() * sizeof(uint64_t); }
  double bytesPerPair() const { return numPairs_ ? static_cast<double>(memoryBytes()) / numPairs_ : 0.0; }

  /// Fixed point: encode(d) = round(d / d_max * 65535); |decode(encode(d)) - d| <= d_max / 131070.
  uint16_t encode(double d) const;
  double decode(uint16_t q) const { return q * (maxDistance_ / 65535.0); }

  /// From rows given explicitly: rows[i] = (j, d) pairs with j < i, d <= maxDistance (any order).
  static GeodesicTable fromRows(const std::vector<std::vector<std::pair<int, double>>>& rows, double maxDistance);

private:
  static int decodeDelta(const uint16_t*& w) {
    const uint16_t first = *w++;
    if (first != 0xFFFF) return first;
    const int v = (static_cast<int>(w[0]) << 16) | w[1];
    w += 2;
    return v;
  }
  void appendRow(int i, std::vector<std::pair<int, uint16_t>>& entries, std::vector<uint16_t>& out) const;

  double maxDistance_ = 0;
  size_t numPairs_ = 0;
  int unconvergedRows_ = 0;
  std::vector<uint64_t> rowStart_{0};
  std::vector<uint16_t> words_;
};

}  // namespace pssm
