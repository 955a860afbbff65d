#include "GeodesicSetup.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Groom/Surface.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/Mesh/MeshRepair.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

namespace pssm::detail {

namespace {
double surfaceArea(const TriangleMesh& m) {
  double a = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Eigen::Vector3d p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}
}  // namespace

TriangleMesh geodesicSurface(const SurfaceDomain<3>& domain, const std::string& input, const OptimizeSettings& s,
                             int particles) {
  TriangleMesh mesh;
  if (const auto* md = dynamic_cast<const MeshSurfaceDomain*>(&domain)) {
    mesh = md->mesh();
  } else if (dynamic_cast<const ImplicitSurfaceDomain<3>*>(&domain)) {
    const auto image = readImage<3>(input);
    mesh = groom::extractSurface(image.GetPointer(), 0.0);
  } else {
    throw InvalidArgument(input + ": geodesics_enabled needs an image or mesh domain");
  }
  const GeodesicSettings& g = s.geodesics;
  int target = mesh.numVertices();
  if (g.remeshPercent < 100)
    target = std::max(3, int(std::lround(g.remeshPercent / 100.0 * mesh.numVertices())));
  else if (g.verticesPerParticle > 0)
    target = std::max(2000, g.verticesPerParticle * std::max(1, particles));
  if (target < mesh.numVertices()) {
    mesh = groom::decimateSurfaceKeepingTopology(mesh, target);
    MeshRepairOptions ro;
    ro.removeUnreferencedVertices = true;
    mesh = repairMesh(mesh, ro);
  }
  return mesh;
}

double geodesicTableRadius(const TriangleMesh& surface, const OptimizeSettings& s, int particles) {
  const double spacing = std::sqrt(2.0 * surfaceArea(surface) / (std::sqrt(3.0) * std::max(1, particles)));
  const double support = s.schedule.optimizer.neighborhoodToSigma * 0.6 * spacing;
  return (s.geodesics.radiusFactor * support + 2 * GeodesicSurfaceDomain::edgeQuantile(surface, 0.95)) / 0.9;
}

std::shared_ptr<GeodesicSurfaceDomain> withGeodesics(std::shared_ptr<const SurfaceDomain<3>> domain,
                                                     const std::string& input, const OptimizeSettings& s,
                                                     int particles) {
  const TriangleMesh surface = geodesicSurface(*domain, input, s, particles);
  GeodesicDomainOptions o;
  o.maxDistance = geodesicTableRadius(surface, s, particles);
  o.interpolation = s.geodesics.interpolation == "two_layer" ? GeodesicInterpolation::TwoLayerBarycentric
                                                             : GeodesicInterpolation::Trilateration;
  o.chordTolerance = s.geodesics.chordTolerance;
  auto g = std::make_shared<GeodesicSurfaceDomain>(std::move(domain), surface, o, input);
  const GeodesicDomainInfo& i = g->info();
  log::info(input + ": geodesic table: " + std::to_string(i.vertices) + " vertices, radius " +
          std::to_string(i.maxDistance) + " (" + std::to_string(i.maxDistance / i.meanEdge) + " mean edges), " +
          std::to_string(i.storedPairs) + " pairs, " + std::to_string(i.lookupBytes / 1048576.0) + " MiB, " +
          std::to_string(i.buildSeconds) + " s");
  if (i.unconvergedRows > 0)
    log::warning(input + ": geodesic table: " + std::to_string(i.unconvergedRows) + " FIM runs did not converge");
  return g;
}

}  // namespace pssm::detail
