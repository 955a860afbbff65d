#pragma once
// "Neighbours within r" for the particles of one domain: a uniform hash grid over positions.
// Building is O(n); moving one particle (Gauss-Seidel) is O(1) expected; a query visits the
// (2*ceil(r/h)+1)^D cells around the point (or every occupied cell when that is fewer).
// Query results are sorted by particle index, so sums over neighbours do not depend on the
// insertion history (a grid rebuilt from a checkpoint answers exactly like the original).
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "pssm/Particles/Geometry.h"

namespace pssm {

struct Neighbor {
  int index = -1;       ///< particle index in the domain
  double distance = 0;  ///< Euclidean distance to the query point, 0 < distance < radius
};

template <unsigned D>
class HashGrid {
public:
  /// cellSize > 0 (InvalidArgument otherwise). A good choice is the typical query radius.
  explicit HashGrid(double cellSize = 1.0);

  /// Replace all points (row i = particle i).
  void rebuild(const PositionsD<D>& positions);
  /// Change the cell size and rehash (positions kept).
  void setCellSize(double cellSize);
  double cellSize() const { return cellSize_; }
  /// Append particle size() at x.
  void append(const PointD<D>& x);
  /// Move particle i (0 <= i < size()) to x.
  void update(int i, const PointD<D>& x);
  std::size_t size() const { return points_.size(); }
  const PointD<D>& point(int i) const { return points_[std::size_t(i)]; }

  /// Every particle j != exclude with 0 < |x_j - x| < radius, sorted by j (reference semantics:
  /// coincident points are not neighbours). `out` is cleared first. exclude = -1: none.
  void query(const PointD<D>& x, double radius, int exclude, std::vector<Neighbor>& out) const;
  /// query() that also tunes the cell size to the radii asked for: it keeps a running mean of the
  /// radii (weight 0.1 for the newest, each clamped to [1/4, 4] cells) and rehashes with cell size = that mean once it is more than
  /// a factor 2 away from the current cell size (cost per query is then about 3^D cells). The
  /// answer is identical to query(); only the speed differs. Not for concurrent use on one grid.
  void queryAdapting(const PointD<D>& x, double radius, int exclude, std::vector<Neighbor>& out);

private:
  using Key = std::uint64_t;
  using Cell = std::array<std::int64_t, D>;
  Cell cellOf(const PointD<D>& x) const;
  static Key keyOf(const Cell& c);
  void insertIntoCell(int i, Key key);
  void removeFromCell(int i);

  double cellSize_;
  double meanRadius_ = 0;  // running mean of queryAdapting radii (0: none yet)
  std::vector<PointD<D>> points_;
  std::vector<Key> keyOfPoint_;
  std::vector<int> slotOfPoint_;  // position of the point inside its cell's vector
  std::unordered_map<Key, std::vector<int>> cells_;
};

/// The reference system's angular weight between neighbours with unit normals ni, nj (notes
/// §4.1): c = ni.nj; w = 1 if c >= flatCutoff, else cos((flatCutoff - c)/(1 + flatCutoff) * pi/2),
/// and weights below 1e-5 become 0. Keeps particles on opposite sides of a thin part apart.
template <unsigned D>
double angularWeight(const PointD<D>& ni, const PointD<D>& nj, double flatCutoff = 0.3);

extern template class HashGrid<2>;
extern template class HashGrid<3>;

}  // namespace pssm
