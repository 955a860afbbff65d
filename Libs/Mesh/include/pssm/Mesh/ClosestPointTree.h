#pragma once
// Closest-point queries on the faces of a triangle mesh, or on a set of segments (a mesh's
// boundary edges), through an axis-aligned bounding-box hierarchy: built once in O(P log P)
// (median split on the longest axis of the centroids, at most 4 primitives a leaf), a query
// visits the nearer child first and prunes boxes farther than the best point found, O(log P)
// typical instead of the O(P) scan of closestSurfacePoint(). Read-only after construction, so
// queries are thread-safe; results are deterministic and ties go to the lowest primitive index.
#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "pssm/Common/TriangleMesh.h"

namespace pssm {

class ClosestPointTree {
public:
  struct Hit {
    int primitive = -1;  ///< face (triangles) or segment index; -1 when nothing is within reach
    /// Weights of the primitive's corners: a face's 3 barycentrics (of F(face, 0..2)), or
    /// (1 - t, t, 0) on segment (a, b).
    Eigen::Vector3d weights = Eigen::Vector3d::Zero();
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double distance = std::numeric_limits<double>::infinity();
  };

  ClosestPointTree() = default;
  /// Over the faces of `mesh` (vertices and faces are copied). Throws InvalidArgument when a face
  /// refers to a missing vertex or a coordinate is not finite.
  explicit ClosestPointTree(const TriangleMesh& mesh);
  /// Over segments between rows of `vertices`.
  ClosestPointTree(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& vertices,
                   const std::vector<std::array<int, 2>>& segments);

  /// The closest point of any primitive to p, or a Hit with primitive -1 when none lies within
  /// maxDistance (or the tree is empty).
  Hit closest(const Eigen::Vector3d& p, double maxDistance = std::numeric_limits<double>::infinity()) const;

  int numPrimitives() const { return static_cast<int>(corners_.size()); }
  int numNodes() const { return static_cast<int>(nodes_.size()); }

private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left = -1, right = -1;  ///< children (internal node)
    int begin = 0, end = 0;     ///< range of order_ (leaf: left == -1)
  };
  void build(int arity);
  int buildNode(int begin, int end, const std::vector<Eigen::Vector3d>& centroids);
  void primitiveClosest(int prim, const Eigen::Vector3d& p, Eigen::Vector3d& weights, Eigen::Vector3d& q) const;

  int arity_ = 3;  ///< 3: triangles, 2: segments
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V_;
  std::vector<std::array<int, 3>> corners_;
  std::vector<Eigen::Vector3d> primLo_, primHi_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace pssm
