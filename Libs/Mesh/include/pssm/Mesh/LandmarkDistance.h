#pragma once
// Geodesic-distance features (dissertation Chapter 6): the distance from each landmark, and
// from curves on the surface, to every vertex. A landmark is placed at its closest surface
// point and solved as a point source (virtual-source update); a curve is one region source, so
// it costs one FIM field whatever its number of points.
#include <vector>

#include <Eigen/Core>

#include "pssm/Mesh/MeshFIM.h"

namespace pssm {

/// One field per landmark (parallel over landmarks; deterministic). `placed`, when given,
/// receives each landmark's surface point; `stats` each field's solver status (converged or
/// stopped at maxSweeps). Throws InvalidArgument when `mesh` does not match `fim`.
std::vector<std::vector<double>> landmarkDistances(const MeshFIM& fim, const TriangleMesh& mesh,
                                                   const std::vector<Eigen::Vector3d>& landmarks,
                                                   const FimOptions& options = {},
                                                   std::vector<SurfacePoint>* placed = nullptr,
                                                   std::vector<FimStatistics>* stats = nullptr);

/// A landmark on the surface: one point, an unordered point set (the distance to the nearest of
/// its points: each is a point source, so the virtual-source update applies) or a polyline (its
/// points joined in order; polylineDistance).
struct SurfaceLandmark {
  std::vector<SurfacePoint> points;
  bool polyline = false;
};

/// One field per landmark (point and point-set landmarks in parallel; deterministic). `stats`
/// receives each field's solver status. Throws InvalidArgument for a landmark without points or
/// a surface point not on `mesh`.
std::vector<std::vector<double>> surfaceLandmarkDistances(const MeshFIM& fim, const TriangleMesh& mesh,
                                                          const std::vector<SurfaceLandmark>& landmarks,
                                                          const FimOptions& options = {},
                                                          std::vector<FimStatistics>* stats = nullptr);

/// Distance to a polyline of 3D points: each segment is sampled at spacing <= spacingFraction x
/// the mean edge length, each sample moved to its closest surface point, and all samples seed
/// one region field (planar updates: a front from a curve is locally a plane wave).
std::vector<double> polylineDistance(const MeshFIM& fim, const TriangleMesh& mesh,
                                     const std::vector<Eigen::Vector3d>& polyline, const FimOptions& options = {},
                                     double spacingFraction = 0.5);

/// Distance to a chain of vertices (each consecutive pair should be neighbours; it is not
/// required): the vertices are one region source at distance 0.
std::vector<double> vertexChainDistance(const MeshFIM& fim, const std::vector<int>& chain,
                                        const FimOptions& options = {});

}  // namespace pssm
