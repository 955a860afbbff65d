#pragma once
// TriangleMesh: the mesh value type shared by IO, Mesh, Groom and Analyze (plain Eigen, no VTK).
#include <map>
#include <string>

#include <Eigen/Core>

namespace pssm {

struct TriangleMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V;  ///< n x 3 vertex positions
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> F;     ///< m x 3 vertex indices, counter-clockwise
  /// Per-vertex arrays (n x k each), e.g. "distance", "pvalue", "Normals".
  std::map<std::string, Eigen::MatrixXd> pointData;

  int numVertices() const { return static_cast<int>(V.rows()); }
  int numFaces() const { return static_cast<int>(F.rows()); }
};

}  // namespace pssm
