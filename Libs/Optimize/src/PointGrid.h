#pragma once
// Exact nearest-neighbour queries over a point set (internal to Optimize: coverage, the coverage
// split and the initial surface alignment). Deterministic: ties go to the lower row.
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
/// Exact nearest-neighbour queries over a fixed point set (a k-d tree; the name stays from the
/// hash grid it replaced, whose answers it gives bit for bit: the same distance expression, ties
/// to the lower row). A query descends to the leaf of x first and prunes a subtree only when its
/// splitting plane is farther than the best distance (with a relative margin of 1e-12 for
/// rounding), so no point at a distance <= the best is ever skipped.
template <unsigned D>
class PointGrid {
public:
  /// `cell`, `extent`: unused (the hash grid's parameters; kept so callers need not change).
  PointGrid(const PositionsD<D>& pts, double cell, double extent) : pts_(pts) {
    (void)cell;
    (void)extent;
    const int n = int(pts.rows());
    order_.resize(std::size_t(n));
    for (int i = 0; i < n; ++i) order_[std::size_t(i)] = i;
    if (n > 0) nodes_.reserve(std::size_t(2 * n / kLeaf + 2)), build(0, n);
  }
  /// Distance from x to the nearest point other than `skip`, and that point's row (-1: none).
  std::pair<double, int> nearest(const PointD<D>& x, int skip = -1) const {
    double best = std::numeric_limits<double>::infinity();
    int bestIndex = -1;
    if (!nodes_.empty()) search(0, x, skip, best, bestIndex);
    return {best, bestIndex};
  }

private:
  static constexpr int kLeaf = 8;
  struct Node {
    int begin, end;        // rows order_[begin, end)
    int axis = -1;         // -1: leaf
    double split = 0;      // children: [begin, mid) have coordinate <= split, [mid, end) >= split
    int left = -1, right = -1;
  };
  int build(int begin, int end) {
    const int id = int(nodes_.size());
    nodes_.push_back({begin, end});
    if (end - begin <= kLeaf) return id;
    PointD<D> lo = PointD<D>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int k = begin; k < end; ++k) {
      const PointD<D> p = pts_.row(order_[std::size_t(k)]).transpose();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    if (!(hi(axis) > lo(axis))) return id;  // all points equal: a leaf
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int a, int b) {
      const double va = pts_(a, axis), vb = pts_(b, axis);
      return va < vb || (va == vb && a < b);
    });
    const double split = pts_(order_[std::size_t(mid)], axis);
    const int left = build(begin, mid), right = build(mid, end);
    Node& n = nodes_[std::size_t(id)];
    n.axis = axis;
    n.split = split;
    n.left = left;
    n.right = right;
    return id;
  }
  void search(int id, const PointD<D>& x, int skip, double& best, int& bestIndex) const {
    const Node& n = nodes_[std::size_t(id)];
    if (n.axis < 0) {
      for (int k = n.begin; k < n.end; ++k) {
        const int j = order_[std::size_t(k)];
        if (j == skip) continue;
        const double d = (pts_.row(j).transpose() - x).norm();
        if (d < best || (d == best && j < bestIndex)) best = d, bestIndex = j;
      }
      return;
    }
    const double diff = x(n.axis) - n.split;
    const int nearSide = diff <= 0 ? n.left : n.right, farSide = diff <= 0 ? n.right : n.left;
    search(nearSide, x, skip, best, bestIndex);
    if (!(std::abs(diff) > best * (1 + 1e-12))) search(farSide, x, skip, best, bestIndex);
  }
  const PositionsD<D>& pts_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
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
