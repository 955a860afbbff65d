#pragma once
// The file layer's set-up of a particle system from OptimizeSettings (internal to Optimize;
// shared by OptimizeRun.cxx and PermutationTest.cxx): domains from the input files through
// DomainRegistry, their constraints, the prefix and Procrustes transforms, initial particles from
// point files and fixed domains. The schedule is the caller's; fixed landmarks are marked after
// it exists (it may place the first particles).
#include <memory>
#include <string>
#include <vector>

#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Optimize/TimeModelOutputs.h"
#include "SurfaceFeatureSetup.h"

namespace pssm::detail {

template <unsigned D>
std::unique_ptr<ParticleSystem<D>> buildParticleSystem(const OptimizeSettings& settings);

/// The schedule's options for these settings (given transforms are the initial alignment).
ScheduleOptions scheduleOptionsOf(const OptimizeSettings& settings);

/// The correspondence features of <mesh_based_attributes> (the reference's attributes): per
/// domain type, scale * world position when use_xyz and scale * world unit normal when
/// use_normals, one scale per component from <attribute_scales>; empty when the tag is off (the
/// schedule's positions). InvalidArgument when the scales do not fit a D-dimensional run.
template <unsigned D>
typename FeatureShapeMatrix<D>::FeatureList attributeFeatures(const OptimizeSettings& settings);

/// Everything the correspondence term measures: attributeFeatures, then (with
/// use_geodesic_landmark_features and no mesh_based_attributes) the positions unless use_xyz is 0,
/// then the landmark and per-vertex attribute features (SurfaceFeatureSetup.h). Empty: positions.
template <unsigned D>
typename FeatureShapeMatrix<D>::FeatureList correspondenceFeatures(const OptimizeSettings& settings,
                                                                   const ParticleSystem<D>& system,
                                                                   std::vector<SurfaceFeatureDomainInfo>* info = nullptr);

/// One name per domain for log messages: its input's stem.
std::vector<std::string> domainNames(const OptimizeSettings& settings);

/// Mark <fixed_landmarks>; InvalidArgument for a particle the domain does not have.
template <unsigned D>
void markFixedLandmarks(ParticleSystem<D>& system, const OptimizeSettings& settings);

/// What writeTimeModelOutputs needs of a run: its shapes' names (first domain's input stem),
/// particle counts, dimension and the shape-space unit; files go to `outputDir`, named with
/// `pointsPrefix` ("" : slope, intercept, ...).
template <unsigned D>
TimeModelOutputInfo timeModelOutputInfo(const ParticleSystem<D>& system, const OptimizeSettings& settings,
                                        const std::string& outputDir, const std::string& pointsPrefix, double unit);

/// The dimension of the run's domains (2 or 3) from its first input; InvalidArgument for an
/// unknown domain type or another dimension.
int runDimension(const OptimizeSettings& settings);

}  // namespace pssm::detail
