#pragma once
// Exact polyhedral geodesics through CGAL's Surface_mesh_shortest_path (Xin-Wang / improved
// Chen-Han), the reference the tests and benchmarks compare MeshFIM with. Test-only dependency.
#include <vector>

#include "pssm/Common/TriangleMesh.h"
#include "pssm/Mesh/SurfacePoint.h"

namespace pssm::testing {

/// Exact distance from a source vertex (or surface point) to every vertex. Throws
/// std::runtime_error when CGAL rejects the mesh (non-manifold or inconsistently oriented).
std::vector<double> cgalExactDistances(const TriangleMesh& mesh, int sourceVertex);
std::vector<double> cgalExactDistances(const TriangleMesh& mesh, const SurfacePoint& source);

}  // namespace pssm::testing
