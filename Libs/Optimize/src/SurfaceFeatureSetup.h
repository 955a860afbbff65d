#pragma once
// Builds the geodesic distance-to-landmark and per-vertex scalar features of a run (internal to
// Optimize; issue 13; docs/algorithms/landmark-features.md): per domain the surface mesh (shared
// with the geodesic interactions when they are on), the landmarks read, label-checked across
// shapes and snapped onto it, one MeshFIM field per landmark, and the .fea / point-data values.
// Every input problem is a ParseError naming the file and line, raised before the optimization.
#include <string>
#include <vector>

#include "pssm/Optimize/CorrespondenceFeatures.h"
#include "pssm/Optimize/OptimizeParameters.h"

namespace pssm::detail {

/// What was built for one domain (the run log and the benchmarks).
struct SurfaceFeatureDomainInfo {
  int vertices = 0, faces = 0;
  int landmarks = 0, landmarkPoints = 0, attributes = 0;
  double maxSnap = 0;       ///< largest landmark snap distance
  double seconds = 0;       ///< surface, snapping and fields (wall)
  int unconvergedFields = 0;
};

/// The landmark features (use_geodesic_landmark_features) and the scalar attribute features
/// (mesh_based_attributes with attributes_per_domain), in that order; empty when both are off.
/// `unit`: the shape-space unit (distances are divided by it). InvalidArgument in 2D.
template <unsigned D>
typename FeatureShapeMatrix<D>::FeatureList surfaceFeatures(const OptimizeSettings& s, const ParticleSystem<D>& system,
                                                            double unit,
                                                            std::vector<SurfaceFeatureDomainInfo>* info = nullptr);

}  // namespace pssm::detail
