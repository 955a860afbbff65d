#pragma once
// Validation and repair of triangle meshes before geodesic work. validateMesh() lists every
// problem, each naming the element; repairMesh() merges duplicate vertices, drops faces that
// repeat a vertex, zero-area faces and duplicate faces, optionally drops unreferenced vertices,
// and throws InvalidArgument naming the edge when a non-manifold edge remains (that cannot be
// repaired without guessing which sheet is meant).
#include <string>
#include <vector>

#include "pssm/Common/TriangleMesh.h"

namespace pssm {

struct MeshRepairOptions {
  /// Vertices closer than this are merged; relative to the bounding-box diagonal.
  double mergeTolerance = 1e-10;
  /// A face is degenerate when its area is below this times the squared mean edge length.
  double areaTolerance = 1e-12;
  /// Drop vertices no face uses (point data follow the renumbering).
  bool removeUnreferencedVertices = false;
};

struct MeshRepairReport {
  int mergedVertices = 0;           ///< vertices merged into an earlier duplicate
  int removedDegenerateFaces = 0;   ///< repeated index or zero area
  int removedDuplicateFaces = 0;    ///< same vertex set as an earlier face
  int removedUnreferencedVertices = 0;
  bool changed() const {
    return mergedVertices + removedDegenerateFaces + removedDuplicateFaces + removedUnreferencedVertices > 0;
  }
  std::string summary() const;
};

/// Every problem found (empty = valid): index out of range, repeated vertex, zero-area face,
/// duplicate vertex, duplicate face, non-manifold edge, non-finite coordinate.
std::vector<std::string> validateMesh(const TriangleMesh& mesh, const MeshRepairOptions& options = {});

/// The repaired copy (the input is not modified). Point data of merged vertices keep the value of
/// the first (lowest index) copy.
TriangleMesh repairMesh(const TriangleMesh& mesh, const MeshRepairOptions& options = {},
                        MeshRepairReport* report = nullptr);

}  // namespace pssm
