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
                                                   const FimOptions& options, std::vector<SurfacePoint>* placed,
                                                   std::vector<FimStatistics>* stats) {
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
  return fim.solveBatch(sources, options, stats);
}

std::vector<std::vector<double>> surfaceLandmarkDistances(const MeshFIM& fim, const TriangleMesh& mesh,
                                                          const std::vector<SurfaceLandmark>& landmarks,
                                                          const FimOptions& options,
                                                          std::vector<FimStatistics>* stats) {
  checkMesh(fim, mesh, "landmark distances");
  std::vector<GeodesicSources> sources;
  std::vector<std::size_t> pointIndex;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].points.empty())
      throw InvalidArgument("landmark distances: landmark " + std::to_string(i) + " has no points");
    for (const auto& p : landmarks[i].points) checkSurfacePoint(mesh, p, "landmark point");
    if (landmarks[i].polyline) continue;
    GeodesicSources s;
    s.points = landmarks[i].points;
    sources.push_back(std::move(s));
    pointIndex.push_back(i);
  }
  std::vector<FimStatistics> pointStats;
  std::vector<std::vector<double>> pointFields = fim.solveBatch(sources, options, &pointStats);
  std::vector<std::vector<double>> out(landmarks.size());
  if (stats) stats->assign(landmarks.size(), FimStatistics{});
  for (std::size_t k = 0; k < pointIndex.size(); ++k) {
    out[pointIndex[k]] = std::move(pointFields[k]);
    if (stats) (*stats)[pointIndex[k]] = pointStats[k];
  }
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (!landmarks[i].polyline) continue;
    std::vector<Eigen::Vector3d> line;
    for (const auto& p : landmarks[i].points) line.push_back(surfacePosition(mesh, p));
    out[i] = polylineDistance(fim, mesh, line, options);
  }
  return out;
}

namespace {
double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
}  // namespace

std::vector<double> polylineDistance(const MeshFIM& fim, const TriangleMesh& mesh,
                                     const std::vector<Eigen::Vector3d>& polyline, const FimOptions& options,
                                     double spacingFraction) {
  checkMesh(fim, mesh, "polyline distance");
  if (polyline.empty()) throw InvalidArgument("polyline distance: the polyline has no points");
  if (!(spacingFraction > 0)) throw InvalidArgument("polyline distance: the sample spacing must be > 0");
  for (size_t i = 0; i < polyline.size(); ++i)
    if (!polyline[i].allFinite())
      throw InvalidArgument("polyline distance: point " + std::to_string(i) + " is not finite");
  const double spacing = spacingFraction * fim.meanEdgeLength();
  // Samples moved onto the surface; consecutive samples form the surface curve's segments.
  std::vector<SurfacePoint> samples;
  samples.push_back(closestSurfacePoint(mesh, polyline[0]));
  for (size_t i = 1; i < polyline.size(); ++i) {
    const double len = (polyline[i] - polyline[i - 1]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    for (int s = 1; s <= steps; ++s)
      samples.push_back(closestSurfacePoint(mesh, polyline[i - 1] + (polyline[i] - polyline[i - 1]) * (double(s) / steps)));
  }
  // Narrow band: the corners of each sample's face get their distance to the nearest curve
  // segment touching that sample (not to the sample itself, which would offset the curve by up
  // to half the spacing).
  GeodesicSources src;
  src.pointSources = false;
  std::vector<Eigen::Vector3d> pos(samples.size());
  for (size_t k = 0; k < samples.size(); ++k) pos[k] = surfacePosition(mesh, samples[k]);
  for (size_t k = 0; k < samples.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(samples[k].face, c);
      const Eigen::Vector3d x = mesh.V.row(v).transpose();
      double d = (x - pos[k]).norm();
      if (k > 0) d = std::min(d, pointSegmentDistance(x, pos[k - 1], pos[k]));
      if (k + 1 < samples.size()) d = std::min(d, pointSegmentDistance(x, pos[k], pos[k + 1]));
      src.vertexValues.emplace_back(v, d);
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
