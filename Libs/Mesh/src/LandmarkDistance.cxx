#include "pssm/Mesh/LandmarkDistance.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
void checkMesh(const MeshFIM& fim, const TriangleMesh& mesh, const char* what) {
  if (mesh.numVertices() != fim.numVertices())
    throw InvalidArgument(std::string(what) + ": the mesh has " + std::to_string(mesh.numVertices()) +
                          " vertices but the solver was built for " + std::to_string(fim.numVertices()));
}
}  // namespace

std::vector<std::vector<double>> landmarkDistances(const MeshFIM& fim, const TriangleMesh& mesh,
                                                   const std::vector<Eigen::Vector3d>& landmarks,
                                                   const FimOptions& options, std::vector<SurfacePoint>* placed) {
  checkMesh(fim, mesh, "landmark distances");
  std::vector<GeodesicSources> sources(landmarks.size());
  std::vector<SurfacePoint> points(landmarks.size());
  for (size_t i = 0; i < landmarks.size(); ++i) {
    if (!landmarks[i].allFinite())
      throw InvalidArgument("landmark distances: landmark " + std::to_string(i) + " is not finite");
    points[i] = closestSurfacePoint(mesh, landmarks[i]);
    sources[i] = GeodesicSources::point(points[i]);
  }
  if (placed) *placed = points;
  return fim.solveBatch(sources, options);
}

std::vector<double> polylineDistance(const MeshFIM& fim, const TriangleMesh& mesh,
                                     const std::vector<Eigen::Vector3d>& polyline, const FimOptions& options,
                                     double spacingFraction) {
  checkMesh(fim, mesh, "polyline distance");
  if (polyline.empty()) throw InvalidArgument("polyline distance: the polyline has no points");
  if (!(spacingFraction > 0)) throw InvalidArgument("polyline distance: the sample spacing must be > 0");
  const double spacing = spacingFraction * fim.meanEdgeLength();
  GeodesicSources src;
  src.pointSources = false;
  auto add = [&](const Eigen::Vector3d& p) { src.points.push_back(closestSurfacePoint(mesh, p)); };
  for (size_t i = 0; i < polyline.size(); ++i)
    if (!polyline[i].allFinite())
      throw InvalidArgument("polyline distance: point " + std::to_string(i) + " is not finite");
  add(polyline[0]);
  for (size_t i = 1; i < polyline.size(); ++i) {
    const double len = (polyline[i] - polyline[i - 1]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    for (int s = 1; s <= steps; ++s) add(polyline[i - 1] + (polyline[i] - polyline[i - 1]) * (double(s) / steps));
  }
  FimOptions o = options;
  o.update = LocalUpdate::Planar;
  return fim.solve(src, o);
}

std::vector<double> vertexChainDistance(const MeshFIM& fim, const std::vector<int>& chain, const FimOptions& options) {
  if (chain.empty()) throw InvalidArgument("vertex-chain distance: the chain has no vertices");
  FimOptions o = options;
  o.update = LocalUpdate::Planar;
  return fim.solve(GeodesicSources::region(chain), o);
}

}  // namespace pssm
