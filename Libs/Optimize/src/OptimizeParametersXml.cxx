// optimizeParametersXml: OptimizeSettings written back as a parameter file (the inverse of
// optimizeSettingsFrom; OptimizeDefaultsTest checks the round trip).
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/TimeShapeModels.h"

#include <Eigen/Geometry>

#include <cmath>
#include <type_traits>

namespace pssm {

namespace {
struct XmlOut {
  std::string text;
  void tag(const std::string& k, const std::string& v) { text += "<" + k + ">" + xmlEscape(v) + "</" + k + ">\n"; }
  void num(const std::string& k, double v) { tag(k, formatDouble17(v)); }
  void integer(const std::string& k, long long v) { tag(k, std::to_string(v)); }
  void flag(const std::string& k, bool v) { tag(k, v ? "1" : "0"); }
  template <class T>
  void list(const std::string& k, const std::vector<T>& v) {
    std::string s;
    for (const auto& x : v) {
      if (!s.empty()) s += " ";
      if constexpr (std::is_floating_point_v<T>) s += formatDouble17(x);
      else s += std::to_string(x);
    }
    tag(k, s);
  }
  void paths(const std::string& k, const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += "\n" + x;
    tag(k, s.empty() ? s : s + "\n");
  }
};
}  // namespace

std::string optimizeParametersXml(const OptimizeSettings& s) {
  XmlOut x;
  x.text = "<?xml version=\"1.0\" ?>\n<!-- ParticleSSM optimize parameters (optimizeParametersXml) -->\n";
  const ScheduleOptions& o = s.schedule;
  const OptimizerOptions& oo = o.optimizer;
  const SurfaceEntropyOptions& so = oo.sampling;
  const ImplicitDomainOptions& im = s.implicitDomain;
  x.integer("domains_per_shape", s.domainsPerShape);
  x.list("number_of_particles", o.numberOfParticles);
  x.paths("inputs", s.inputs);
  if (!s.pointFiles.empty()) x.paths("point_files", s.pointFiles);
  x.tag("transform_file", s.transformFile);
  x.tag("prefix_transform_file", s.prefixTransformFile);
  x.tag("output_dir", s.outputDir);
  x.tag("output_transform_file", s.outputTransformFile);
  x.tag("output_points_prefix", s.outputPointsPrefix);
  x.integer("random_seed", (long long)o.randomSeed);
  x.integer("processing_mode", o.processingMode);
  x.integer("adaptivity_mode", o.adaptivityMode);
  x.num("adaptivity_strength", o.adaptivityStrength);
  x.integer("pairwise_potential_type", 0);
  x.integer("optimization_iterations", o.optimizationIterations);
  x.integer("optimization_iterations_completed", o.optimizationIterationsCompleted);
  x.integer("iterations_per_split", o.iterationsPerSplit);
  x.num("init_criterion", o.initCriterion);
  x.num("opt_criterion", o.optCriterion);
  x.flag("use_shape_statistics_in_init", o.useShapeStatisticsInInit);
  x.integer("procrustes_interval", o.procrustesInterval);
  x.flag("procrustes_scaling", o.procrustesScaling);
  x.flag("procrustes_rotation_translation", o.procrustesRotationTranslation);
  x.integer("split_placement", o.splitPlacement);
  x.flag("initial_alignment", o.initialAlignment);
  x.num("relative_weighting", o.relativeWeighting);
  x.num("initial_relative_weighting", o.initialRelativeWeighting);
  x.num("starting_regularization", o.startingRegularization);
  x.num("ending_regularization", o.endingRegularization);
  x.integer("recompute_regularization_interval", o.recomputeRegularizationInterval);
  x.flag("save_init_splits", s.saveInitSplits);
  x.integer("checkpointing_interval", s.checkpointingInterval);
  x.integer("keep_checkpoints", s.keepCheckpoints);
  x.num("narrow_band", im.narrowBand);
  x.tag("domain_type", s.domainType);
  x.flag("geodesics_enabled", s.geodesics.enabled);
  x.num("geodesic_remesh_percent", s.geodesics.remeshPercent);
  x.num("geodesic_radius_factor", s.geodesics.radiusFactor);
  x.integer("geodesic_vertices_per_particle", s.geodesics.verticesPerParticle);
  x.tag("geodesic_interpolation", s.geodesics.interpolation);
  x.flag("geodesic_shortcut_report", s.geodesics.shortcutReport);
  x.num("geodesic_chord_tolerance", s.geodesics.chordTolerance);
  // constraints
  bool anyPlane = false, anySphere = false;
  std::vector<int> planeCounts, sphereCounts;
  std::vector<double> planes, radii, centers;
  for (std::size_t d = 0; d < s.planes.size(); ++d) {
    planeCounts.push_back(int(s.planes[d].size()));
    for (const auto& pl : s.planes[d]) {
      anyPlane = true;
      const Vector3 n = pl.normal.normalized();
      const Vector3 u = (std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY()).cross(n).normalized();
      const Vector3 v = n.cross(u);  // u x v = n
      for (const Vector3& q : {pl.point, Vector3(pl.point + u), Vector3(pl.point + v)})
        for (int k = 0; k < 3; ++k) planes.push_back(q[k]);
    }
  }
  for (std::size_t d = 0; d < s.spheres.size(); ++d) {
    sphereCounts.push_back(int(s.spheres[d].size()));
    for (const auto& sp : s.spheres[d]) {
      anySphere = true;
      radii.push_back(sp.radius);
      for (int k = 0; k < 3; ++k) centers.push_back(sp.center[k]);
    }
  }
  if (anyPlane) {
    x.list("num_planes_per_input", planeCounts);
    x.list("cutting_planes", planes);
  }
  if (anySphere) {
    x.list("spheres_per_domain", sphereCounts);
    x.list("sphere_radii", radii);
    x.list("sphere_centers", centers);
  }
  if (!s.fixedLandmarks.empty()) {
    std::vector<int> v;
    for (const auto& [dom, i] : s.fixedLandmarks) {
      v.push_back(dom);
      v.push_back(i);
    }
    x.list("fixed_landmarks", v);
  }
  if (!s.fixedDomains.empty()) x.list("fixed_domains", s.fixedDomains);
  x.flag("mesh_based_attributes", s.meshBasedAttributes);
  if (!s.useXyz.empty()) x.list("use_xyz", std::vector<int>(s.useXyz.begin(), s.useXyz.end()));
  if (!s.useNormals.empty()) x.list("use_normals", std::vector<int>(s.useNormals.begin(), s.useNormals.end()));
  if (!s.attributesPerDomain.empty()) x.list("attributes_per_domain", s.attributesPerDomain);
  if (!s.attributeScales.empty()) x.list("attribute_scales", s.attributeScales);
  const SurfaceFeatureSettings& sf = s.surfaceFeatures;
  x.flag("use_geodesic_landmark_features", sf.landmarks);
  if (!sf.landmarkFiles.empty()) x.paths("landmark_files", sf.landmarkFiles);
  if (!sf.landmarkLabels.empty()) x.paths("landmark_labels", sf.landmarkLabels);
  x.num("geodesic_landmark_scale", sf.landmarkScale);
  x.flag("apply_log", sf.applyLog);
  x.tag("landmark_curves", sf.polylines ? "polyline" : "points");
  x.num("landmark_snap_tolerance", sf.snapTolerance);
  x.tag("feature_gradient", sf.faceGradient ? "face" : "vertex");
  if (!sf.meshFiles.empty()) x.paths("mesh_files", sf.meshFiles);
  if (!sf.attributeFiles.empty()) x.paths("attribute_files", sf.attributeFiles);
  if (!sf.attributePointData.empty()) x.paths("attribute_point_data", sf.attributePointData);
  // ParticleSSM's own options
  x.tag("shape_model", o.shapeModel);
  if (!o.shapeModelInput.explanatory.empty()) x.list("explanatory_variable", o.shapeModelInput.explanatory);
  {
    // subjects as the reference's equal blocks when they are (else the count cannot say it)
    const auto& sub = o.shapeModelInput.subjects;
    int tps = 1;
    while (std::size_t(tps) < sub.size() && sub[std::size_t(tps)] == sub[0]) ++tps;
    if (!sub.empty() && sub == subjectsFromTimepointsPerSubject(int(sub.size()), tps)) x.integer("timepts_per_subject", tps);
    else x.integer("timepts_per_subject", 1);
  }
  x.integer("mean_model_iterations", o.meanModelIterations);
  x.integer("mixed_effects_iterations", o.shapeModelInput.mixedEffectsIterations);
  x.num("mixed_effects_tolerance", o.shapeModelInput.mixedEffectsTolerance);
  x.integer("mixed_effects_warm_iterations", o.shapeModelInput.mixedEffectsWarmIterations);
  x.num("normal_entropy", o.normalEntropy);
  x.num("normal_entropy_scale", o.normalEntropyScale);
  x.integer("early_stop_patience", o.earlyStopPatience);
  x.integer("procrustes_minimum_points", o.procrustesMinimumPoints);
  x.num("procrustes_tolerance", o.procrustesTolerance);
  x.integer("procrustes_iterations", o.procrustesIterations);
  x.flag("drift_free_initialization", o.driftFreeInitialization);
  x.integer("coverage_samples", o.coverageSamples);
  x.num("split_offset", o.splitOffset);
  x.num("neighborhood_to_sigma", oo.neighborhoodToSigma);
  x.num("max_radius_factor", oo.maxRadiusFactor);
  x.num("flat_cutoff", oo.flatCutoff);
  x.num("virtual_particle_weight", oo.virtualParticleWeight);
  x.flag("sufficient_decrease", oo.sufficientDecrease);
  x.num("armijo", oo.armijo);
  x.num("backtrack_factor", oo.backtrackFactor);
  x.num("time_step_factor", oo.timeStepFactor);
  x.integer("max_step_trials", oo.maxStepTrials);
  x.num("max_time_step", oo.maxTimeStep);
  x.num("min_time_step", oo.minTimeStep);
  x.num("density_epsilon", so.densityEpsilon);
  x.num("sigma_precision", so.sigmaPrecision);
  x.integer("sigma_newton_iterations", so.maxNewtonIterations);
  x.num("min_sigma", so.minSigma);
  x.num("max_move_factor", so.maxMoveFactor);
  x.num("projection_tolerance", im.projectionTolerance);
  x.integer("projection_iterations", im.maxNewtonIterations);
  x.num("curvature_smoothing", im.curvatureSmoothing);
  if (!im.firstParticleDirection.empty()) x.list("first_particle_direction", im.firstParticleDirection);
  return x.text;
}

}  // namespace pssm
