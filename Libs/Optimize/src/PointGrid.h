#pragma once
// Uniform hash grid of points with exact nearest-neighbour queries (internal to Optimize:
// coverage and the initial surface alignment). Deterministic: ties go to the lower row.
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "pssm/Particles/Geometry.h"

namespace pssm::detail {
/// Uniform hash grid of points for exact nearest-neighbour queries by growing shells of cells.
template <unsigned D>
class PointGrid {
public:
  using Key = std::array<long, D>;
  /// `extent`: the largest side of a box holding the points and every query point.
  PointGrid(const PositionsD<D>& pts, double cell, double extent)
      : pts_(pts), cell_(cell), maxRing_(long(std::ceil(extent / cell)) + 2) {
    for (Eigen::Index i = 0; i < pts.rows(); ++i) cells_[keyOf(pts.row(i).transpose())].push_back(int(i));
  }
  /// Distance from x to the nearest point other than `skip`, and that point's row (-1: none).
  std::pair<double, int> nearest(const PointD<D>& x, int skip = -1) const {
    const Key c = keyOf(x);
    double best = std::numeric_limits<double>::infinity();
    int bestIndex = -1;
    for (long r = 0;; ++r) {
      // every point in a cell at Chebyshev ring r is at least (r - 1) * cell away
      if (std::isfinite(best) && best <= double(r - 1) * cell_) break;
      if (r > maxRing_) break;
      visitRing(c, r, [&](const std::vector<int>& ids) {
        for (int j : ids) {
          if (j == skip) continue;
          const double d = (pts_.row(j).transpose() - x).norm();
          if (d < best || (d == best && j < bestIndex)) best = d, bestIndex = j;
        }
      });
    }
    return {best, bestIndex};
  }

private:
  Key keyOf(const PointD<D>& x) const {
    Key k;
    for (unsigned a = 0; a < D; ++a) k[a] = long(std::floor(x[a] / cell_));
    return k;
  }
  template <class F>
  void visitRing(const Key& c, long r, F&& f) const {
    Key k;
    std::function<void(unsigned, bool)> rec = [&](unsigned a, bool onShell) {
      if (a == D) {
        if (!onShell) return;
        auto it = cells_.find(k);
        if (it != cells_.end()) f(it->second);
        return;
      }
      // on the last axis, a cell not yet on the shell must take o = -r or r: skip the interior
      const long step = (a + 1 == D && !onShell && r > 0) ? 2 * r : 1;
      for (long o = -r; o <= r; o += step) {
        k[a] = c[a] + o;
        rec(a + 1, onShell || o == -r || o == r);
      }
    };
    rec(0, r == 0);
  }
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = 1469598103934665603ull;
      for (long v : k) h = (h ^ std::size_t(v)) * 1099511628211ull;
      return h;
    }
  };
  const PositionsD<D>& pts_;
  double cell_;
  std::unordered_map<Key, std::vector<int>, Hash> cells_;
  long maxRing_;
};
/// Surface samples with their grid: nearest(x) is the row of the sample closest to x (ties: the
/// lower row), for queries anywhere (the grid spans four times the samples' extent).
template <unsigned D>
struct SampleIndex {
  PositionsD<D> points;
  std::unique_ptr<PointGrid<D>> grid;
  explicit SampleIndex(const std::vector<PointD<D>>& samples) : points(Eigen::Index(samples.size()), int(D)) {
    for (std::size_t k = 0; k < samples.size(); ++k) points.row(Eigen::Index(k)) = samples[k].transpose();
    if (samples.empty()) return;
    const double extent = std::max((points.colwise().maxCoeff() - points.colwise().minCoeff()).maxCoeff(), 1e-12);
    const double cell = extent / std::max(1.0, std::pow(double(samples.size()), 1.0 / double(D - 1)));
    grid = std::make_unique<PointGrid<D>>(points, cell, 4 * extent);
  }
  SampleIndex(const SampleIndex&) = delete;  // the grid refers to `points`
  SampleIndex& operator=(const SampleIndex&) = delete;
  int nearest(const PointD<D>& x) const { return grid->nearest(x).second; }
};

}  // namespace pssm::detail
