#include "pssm/Particles/Neighborhood.h"

#include <algorithm>
#include <cmath>

#include "pssm/Common/Exceptions.h"

namespace pssm {
namespace {

inline std::uint64_t mix(std::uint64_t z) {  // splitmix64 finalizer
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

template <unsigned D>
HashGrid<D>::HashGrid(double cellSize) : cellSize_(cellSize) {
  if (!(cellSize > 0) || !std::isfinite(cellSize))
    throw InvalidArgument("neighbourhood grid: cell size must be positive and finite");
}

template <unsigned D>
typename HashGrid<D>::Cell HashGrid<D>::cellOf(const PointD<D>& x) const {
  Cell c;
  for (unsigned a = 0; a < D; ++a) {
    // Clamp so that absurd coordinates cannot overflow; clamped points merely share cells.
    const double v = std::clamp(std::floor(x(a) / cellSize_), -1e15, 1e15);
    c[a] = std::int64_t(v);
  }
  return c;
}

template <unsigned D>
typename HashGrid<D>::Key HashGrid<D>::keyOf(const Cell& c) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (unsigned a = 0; a < D; ++a) h = mix(h ^ std::uint64_t(c[a]));
  return h;
}

template <unsigned D>
void HashGrid<D>::insertIntoCell(int i, Key key) {
  auto& cell = cells_[key];
  keyOfPoint_[std::size_t(i)] = key;
  slotOfPoint_[std::size_t(i)] = int(cell.size());
  cell.push_back(i);
}

template <unsigned D>
void HashGrid<D>::removeFromCell(int i) {
  const auto it = cells_.find(keyOfPoint_[std::size_t(i)]);
  auto& cell = it->second;
  const int slot = slotOfPoint_[std::size_t(i)];
  const int last = cell.back();
  cell[std::size_t(slot)] = last;
  slotOfPoint_[std::size_t(last)] = slot;
  cell.pop_back();
  if (cell.empty()) cells_.erase(it);
}

template <unsigned D>
void HashGrid<D>::rebuild(const PositionsD<D>& positions) {
  points_.clear();
  keyOfPoint_.clear();
  slotOfPoint_.clear();
  cells_.clear();
  for (Eigen::Index i = 0; i < positions.rows(); ++i) append(positions.row(i).transpose());
}

template <unsigned D>
void HashGrid<D>::setCellSize(double cellSize) {
  if (!(cellSize > 0) || !std::isfinite(cellSize))
    throw InvalidArgument("neighbourhood grid: cell size must be positive and finite");
  cellSize_ = cellSize;
  const std::vector<PointD<D>> pts = points_;
  points_.clear();
  keyOfPoint_.clear();
  slotOfPoint_.clear();
  cells_.clear();
  for (const auto& p : pts) append(p);
}

template <unsigned D>
void HashGrid<D>::append(const PointD<D>& x) {
  const int i = int(points_.size());
  points_.push_back(x);
  keyOfPoint_.push_back(0);
  slotOfPoint_.push_back(0);
  insertIntoCell(i, keyOf(cellOf(x)));
}

template <unsigned D>
void HashGrid<D>::update(int i, const PointD<D>& x) {
  points_[std::size_t(i)] = x;
  const Key key = keyOf(cellOf(x));
  if (key == keyOfPoint_[std::size_t(i)]) return;
  removeFromCell(i);
  insertIntoCell(i, key);
}

template <unsigned D>
void HashGrid<D>::query(const PointD<D>& x, double radius, int exclude,
                        std::vector<Neighbor>& out) const {
  out.clear();
  if (!(radius > 0)) return;
  const double r2 = radius * radius;
  auto consider = [&](const std::vector<int>& cell) {
    for (int j : cell) {
      if (j == exclude) continue;
      const double d2 = (points_[std::size_t(j)] - x).squaredNorm();
      if (d2 > 0 && d2 < r2) out.push_back({j, std::sqrt(d2)});
    }
  };
  const double reach = std::ceil(radius / cellSize_);
  double visits = 1;
  for (unsigned a = 0; a < D; ++a) visits *= 2 * reach + 1;
  if (visits >= double(cells_.size())) {
    for (const auto& kv : cells_) consider(kv.second);
  } else {
    const Cell lo = cellOf(x - PointD<D>::Constant(radius));
    const Cell hi = cellOf(x + PointD<D>::Constant(radius));
    Cell c = lo;
    while (true) {
      const auto it = cells_.find(keyOf(c));
      if (it != cells_.end()) consider(it->second);
      unsigned a = 0;
      for (; a < D; ++a) {
        if (++c[a] <= hi[a]) break;
        c[a] = lo[a];
      }
      if (a == D) break;
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Neighbor& a, const Neighbor& b) { return a.index < b.index; });
  // Distinct cells can share a hash key: drop the repeated visits.
  out.erase(std::unique(out.begin(), out.end(),
                        [](const Neighbor& a, const Neighbor& b) { return a.index == b.index; }),
            out.end());
}

template <unsigned D>
void HashGrid<D>::queryAdapting(const PointD<D>& x, double radius, int exclude,
                                std::vector<Neighbor>& out) {
  if (radius > 0 && std::isfinite(radius)) {
    // an outlier (a radius doubled to the whole domain) moves the mean by at most 0.4 cells: no
    // rehash of every point for one query, and none back a few queries later
    const double r = std::min(std::max(radius, 0.25 * cellSize_), 4 * cellSize_);
    meanRadius_ = meanRadius_ > 0 ? 0.9 * meanRadius_ + 0.1 * r : radius;
    if (meanRadius_ > 2 * cellSize_ || meanRadius_ < 0.5 * cellSize_) setCellSize(meanRadius_);
  }
  query(x, radius, exclude, out);
}

template <unsigned D>
double angularWeight(const PointD<D>& ni, const PointD<D>& nj, double flatCutoff) {
  const double c = ni.dot(nj);
  if (c >= flatCutoff) return 1.0;
  const double w = std::cos((flatCutoff - c) / (1.0 + flatCutoff) * (M_PI / 2));
  return w < 1e-5 ? 0.0 : w;
}

template class HashGrid<2>;
template class HashGrid<3>;
template double angularWeight<2>(const PointD<2>&, const PointD<2>&, double);
template double angularWeight<3>(const PointD<3>&, const PointD<3>&, double);

}  // namespace pssm
