#include "pssm/Mesh/ClosestPointTree.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/SurfacePoint.h"

namespace pssm {

namespace {
constexpr int kLeafSize = 4;

double boxDistance2(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.squaredNorm();
}
}  // namespace

ClosestPointTree::ClosestPointTree(const TriangleMesh& mesh) : arity_(3), V_(mesh.V) {
  corners_.resize(std::size_t(mesh.numFaces()));
  for (int f = 0; f < mesh.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) corners_[std::size_t(f)][std::size_t(k)] = mesh.F(f, k);
  build(3);
}

ClosestPointTree::ClosestPointTree(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& vertices,
                                   const std::vector<std::array<int, 2>>& segments)
    : arity_(2), V_(vertices) {
  corners_.reserve(segments.size());
  for (const auto& s : segments) corners_.push_back({s[0], s[1], s[1]});
  build(2);
}

void ClosestPointTree::build(int arity) {
  const int n = numPrimitives();
  primLo_.resize(std::size_t(n));
  primHi_.resize(std::size_t(n));
  std::vector<Eigen::Vector3d> centroids(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo, c = Eigen::Vector3d::Zero();
    for (int k = 0; k < arity; ++k) {
      const int v = corners_[std::size_t(i)][std::size_t(k)];
      if (v < 0 || v >= V_.rows())
        throw InvalidArgument("closest-point tree: primitive " + std::to_string(i) + " refers to vertex " +
                              std::to_string(v) + ", but there are " + std::to_string(V_.rows()) + " vertices");
      const Eigen::Vector3d x = V_.row(v).transpose();
      if (!x.allFinite())
        throw InvalidArgument("closest-point tree: vertex " + std::to_string(v) + " has a non-finite coordinate");
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
      c += x;
    }
    primLo_[std::size_t(i)] = lo;
    primHi_[std::size_t(i)] = hi;
    centroids[std::size_t(i)] = c / arity;
  }
  order_.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) order_[std::size_t(i)] = i;
  nodes_.clear();
  if (n > 0) {
    nodes_.reserve(std::size_t(2 * (n / kLeafSize + 1)));
    buildNode(0, n, centroids);
  }
}

int ClosestPointTree::buildNode(int begin, int end, const std::vector<Eigen::Vector3d>& centroids) {
  const int id = numNodes();
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d clo = lo, chi = hi;
  for (int i = begin; i < end; ++i) {
    const int p = order_[std::size_t(i)];
    lo = lo.cwiseMin(primLo_[std::size_t(p)]);
    hi = hi.cwiseMax(primHi_[std::size_t(p)]);
    clo = clo.cwiseMin(centroids[std::size_t(p)]);
    chi = chi.cwiseMax(centroids[std::size_t(p)]);
  }
  nodes_[std::size_t(id)].lo = lo;
  nodes_[std::size_t(id)].hi = hi;
  nodes_[std::size_t(id)].begin = begin;
  nodes_[std::size_t(id)].end = end;
  if (end - begin <= kLeafSize) return id;
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  // Median by (centroid coordinate, index): a strict total order, so the tree does not depend on
  // the standard library's nth_element.
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int a, int b) {
    const double ca = centroids[std::size_t(a)](axis), cb = centroids[std::size_t(b)](axis);
    return ca < cb || (ca == cb && a < b);
  });
  const int left = buildNode(begin, mid, centroids);
  const int right = buildNode(mid, end, centroids);
  nodes_[std::size_t(id)].left = left;
  nodes_[std::size_t(id)].right = right;
  return id;
}

void ClosestPointTree::primitiveClosest(int prim, const Eigen::Vector3d& p, Eigen::Vector3d& w,
                                        Eigen::Vector3d& q) const {
  const auto& c = corners_[std::size_t(prim)];
  const Eigen::Vector3d a = V_.row(c[0]).transpose(), b = V_.row(c[1]).transpose();
  if (arity_ == 2) {
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    w = Eigen::Vector3d(1 - t, t, 0);
    q = a + t * ab;
    return;
  }
  const Eigen::Vector3d cc = V_.row(c[2]).transpose();
  w = closestPointBarycentric(p, a, b, cc);
  q = w[0] * a + w[1] * b + w[2] * cc;
}

ClosestPointTree::Hit ClosestPointTree::closest(const Eigen::Vector3d& p, double maxDistance) const {
  Hit hit;
  if (nodes_.empty() || !p.allFinite()) return hit;
  double best = maxDistance < std::numeric_limits<double>::infinity() ? maxDistance * maxDistance
                                                                         : std::numeric_limits<double>::infinity();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  Eigen::Vector3d w, q;
  while (top > 0) {
    const Node& nd = nodes_[std::size_t(stack[--top])];
    if (boxDistance2(p, nd.lo, nd.hi) > best) continue;
    if (nd.left < 0) {
      for (int i = nd.begin; i < nd.end; ++i) {
        const int prim = order_[std::size_t(i)];
        if (boxDistance2(p, primLo_[std::size_t(prim)], primHi_[std::size_t(prim)]) > best) continue;
        primitiveClosest(prim, p, w, q);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best || (d2 == best && (hit.primitive < 0 || prim < hit.primitive))) {
          best = d2;
          hit.primitive = prim;
          hit.weights = w;
          hit.point = q;
        }
      }
      continue;
    }
    // Push the farther child first so that the nearer one is searched first.
    const Node& l = nodes_[std::size_t(nd.left)];
    const Node& r = nodes_[std::size_t(nd.right)];
    const double dl = boxDistance2(p, l.lo, l.hi), dr = boxDistance2(p, r.lo, r.hi);
    if (dl <= dr) {
      stack[top++] = nd.right;
      stack[top++] = nd.left;
    } else {
      stack[top++] = nd.left;
      stack[top++] = nd.right;
    }
  }
  if (hit.primitive >= 0) hit.distance = std::sqrt(best);
  return hit;
}

}  // namespace pssm
