#pragma once
// Builds the geodesic decorator of a domain for geodesics_enabled (GeodesicSurfaceDomain): the
// surface mesh (a mesh domain's own, or extracted from an image domain's distance transform),
// its decimation and the table radius from the final particle count.
// docs/algorithms/geodesic-interactions.md.
#include <memory>
#include <string>

#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Particles/GeodesicSurfaceDomain.h"

namespace pssm::detail {

/// The surface the geodesics of `domain` (read from `input`) are computed on, decimated by the
/// settings' rules for `particles` final particles.
TriangleMesh geodesicSurface(const SurfaceDomain<3>& domain, const std::string& input, const OptimizeSettings& s,
                             int particles);

/// The table radius d_max for `particles` final particles on `surface` (see the
/// geodesic_radius_factor tag).
double geodesicTableRadius(const TriangleMesh& surface, const OptimizeSettings& s, int particles);

/// The decorated domain (constraints copied from `domain`).
std::shared_ptr<GeodesicSurfaceDomain> withGeodesics(std::shared_ptr<const SurfaceDomain<3>> domain,
                                                     const std::string& input, const OptimizeSettings& s,
                                                     int particles);

}  // namespace pssm::detail
