#include "CgalExact.h"

#include <stdexcept>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

namespace pssm::testing {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<Kernel::Point_3>;
using Traits = CGAL::Surface_mesh_shortest_path_traits<Kernel, SM>;
using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;

SM toSurfaceMesh(const TriangleMesh& m, std::vector<SM::Face_index>& faceMap) {
  SM sm;
  std::vector<SM::Vertex_index> vs(m.numVertices());
  for (int i = 0; i < m.numVertices(); ++i) vs[i] = sm.add_vertex(Kernel::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2)));
  faceMap.resize(m.numFaces());
  for (int f = 0; f < m.numFaces(); ++f) {
    faceMap[f] = sm.add_face(vs[m.F(f, 0)], vs[m.F(f, 1)], vs[m.F(f, 2)]);
    if (faceMap[f] == SM::null_face())
      throw std::runtime_error("CGAL rejected face " + std::to_string(f) + " (non-manifold or inconsistent orientation)");
  }
  return sm;
}

std::vector<double> allDistances(const SM& sm, ShortestPath& ssp, int n) {
  ssp.build_sequence_tree();
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) d[i] = ssp.shortest_distance_to_source_points(SM::Vertex_index(i)).first;
  return d;
}
}  // namespace

std::vector<double> cgalExactDistances(const TriangleMesh& mesh, int sourceVertex) {
  std::vector<SM::Face_index> faceMap;
  SM sm = toSurfaceMesh(mesh, faceMap);
  ShortestPath ssp(sm);
  ssp.add_source_point(SM::Vertex_index(sourceVertex));
  return allDistances(sm, ssp, mesh.numVertices());
}

std::vector<double> cgalExactDistances(const TriangleMesh& mesh, const SurfacePoint& source) {
  std::vector<SM::Face_index> faceMap;
  SM sm = toSurfaceMesh(mesh, faceMap);
  const SM::Face_index f = faceMap[source.face];
  const auto h = sm.halfedge(f);
  // CGAL's weights follow source(h), target(h), target(next(h)); ours follow F(face, 0..2).
  const int order[3] = {static_cast<int>(sm.source(h)), static_cast<int>(sm.target(h)),
                        static_cast<int>(sm.target(sm.next(h)))};
  double w[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c)
      if (order[k] == mesh.F(source.face, c)) w[k] = source.bary[c];
  ShortestPath ssp(sm);
  ssp.add_source_point(f, ShortestPath::Barycentric_coordinates{{w[0], w[1], w[2]}});
  return allDistances(sm, ssp, mesh.numVertices());
}

}  // namespace pssm::testing
