#include "pssm/Optimize/Schedule.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "PointGrid.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Optimize/ConsensusSplit.h"
#include "pssm/Optimize/Coverage.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/SurfaceAlignment.h"

namespace pssm {

// ---- options ------------------------------------------------------------------------------

namespace {

/// The table's range of `tag`, applied to a value set in C++ (same message as the XML reader's).
void checkTag(const std::string& tag, double v) {
  const ParamSpec* spec = optimizeParameterTable().find(tag);
  if (!spec) throw InvalidArgument("internal: no parameter <" + tag + ">");
  if (!std::isfinite(v)) throw InvalidArgument("tag <" + tag + "> value " + formatDouble(v) + " is not finite");
  if (v < spec->minValue || v > spec->maxValue) {
    const std::string r = std::isfinite(spec->minValue) && std::isfinite(spec->maxValue)
                              ? "[" + formatDouble(spec->minValue) + ", " + formatDouble(spec->maxValue) + "]"
                          : std::isfinite(spec->minValue) ? ">= " + formatDouble(spec->minValue)
                                                          : "<= " + formatDouble(spec->maxValue);
    throw InvalidArgument("tag <" + tag + "> value " + formatDouble(v) + " is out of range (must be " + r + ")");
  }
}

}  // namespace

void validateScheduleOptions(const ScheduleOptions& o, int domainsPerShape) {
  if (int(o.numberOfParticles.size()) != domainsPerShape)
    throw InvalidArgument("<number_of_particles> has " + std::to_string(o.numberOfParticles.size()) +
                          " entries but there are " + std::to_string(domainsPerShape) + " domains per shape");
  for (int n : o.numberOfParticles) checkTag("number_of_particles", n);
  checkTag("processing_mode", o.processingMode);
  checkTag("adaptivity_mode", o.adaptivityMode);
  if (o.adaptivityMode == 2)
    throw InvalidArgument("<adaptivity_mode> 2 (qualifier) is not implemented; use 0, 1 or 3");
  checkTag("adaptivity_strength", o.adaptivityStrength);
  checkTag("optimization_iterations", o.optimizationIterations);
  checkTag("optimization_iterations_completed", o.optimizationIterationsCompleted);
  if (o.optimizationIterationsCompleted > o.optimizationIterations)
    throw InvalidArgument("<optimization_iterations_completed> exceeds <optimization_iterations>");
  checkTag("iterations_per_split", o.iterationsPerSplit);
  checkTag("init_criterion", o.initCriterion);
  checkTag("opt_criterion", o.optCriterion);
  checkTag("early_stop_patience", o.earlyStopPatience);
  checkTag("procrustes_interval", o.procrustesInterval);
  checkTag("procrustes_minimum_points", o.procrustesMinimumPoints);
  checkTag("procrustes_tolerance", o.procrustesTolerance);
  checkTag("procrustes_iterations", o.procrustesIterations);
  checkTag("split_placement", o.splitPlacement);
  checkTag("split_offset", o.splitOffset);
  checkTag("relative_weighting", o.relativeWeighting);
  checkTag("initial_relative_weighting", o.initialRelativeWeighting);
  checkTag("starting_regularization", o.startingRegularization);
  checkTag("ending_regularization", o.endingRegularization);
  checkTag("recompute_regularization_interval", o.recomputeRegularizationInterval);
  checkTag("random_seed", double(o.randomSeed));
  checkTag("coverage_samples", o.coverageSamples);
  checkTag("mean_model_iterations", o.meanModelIterations);
  checkTag("normal_entropy", o.normalEntropy);
  checkTag("normal_entropy_scale", o.normalEntropyScale);
  if (o.shapeModel != "mean" && o.optimizationIterations > 0 && o.meanModelIterations >= o.optimizationIterations)
    throw InvalidArgument("<mean_model_iterations> " + std::to_string(o.meanModelIterations) +
                          " leaves no optimization iteration for <shape_model> " + o.shapeModel +
                          " (<optimization_iterations> " + std::to_string(o.optimizationIterations) + ")");
  shapeModelType(o.shapeModel);  // throws for an unknown name
  const OptimizerOptions& oo = o.optimizer;
  checkTag("neighborhood_to_sigma", oo.neighborhoodToSigma);
  checkTag("max_radius_factor", oo.maxRadiusFactor);
  checkTag("flat_cutoff", oo.flatCutoff);
  checkTag("virtual_particle_weight", oo.virtualParticleWeight);
  checkTag("time_step_factor", oo.timeStepFactor);
  checkTag("max_step_trials", oo.maxStepTrials);
  checkTag("armijo", oo.armijo);
  checkTag("backtrack_factor", oo.backtrackFactor);
  checkTag("max_time_step", oo.maxTimeStep);
  checkTag("min_time_step", oo.minTimeStep);
  if (oo.minTimeStep > oo.maxTimeStep)
    throw InvalidArgument("<min_time_step> " + formatDouble(oo.minTimeStep) + " exceeds <max_time_step> " +
                          formatDouble(oo.maxTimeStep));
  const SurfaceEntropyOptions& so = oo.sampling;
  checkTag("density_epsilon", so.densityEpsilon);
  checkTag("sigma_precision", so.sigmaPrecision);
  checkTag("sigma_newton_iterations", so.maxNewtonIterations);
  checkTag("min_sigma", so.minSigma);
  checkTag("max_move_factor", so.maxMoveFactor);
}

// ---- the plan -----------------------------------------------------------------------------

namespace {

PhaseSettings phaseBase(const ScheduleOptions& o, const std::string& name, int iterations, double weight,
                        bool entropy, double criterion, double rho) {
  PhaseSettings p;
  p.name = name;
  p.iterations = iterations;
  p.weight = weight;
  p.startRegularization = o.startingRegularization;
  p.endRegularization = o.endingRegularization;
  p.regularizationInterval = o.recomputeRegularizationInterval;
  p.criterion = criterion;
  p.patience = o.earlyStopPatience;
  p.procrustesInterval = o.procrustesInterval;
  p.procrustes.scaling = o.procrustesScaling;
  p.procrustes.rotation = o.procrustesRotationTranslation;
  p.procrustes.translation = o.procrustesRotationTranslation;
  p.procrustes.minimumPoints = o.procrustesMinimumPoints;
  p.procrustes.tolerance = o.procrustesTolerance;
  p.procrustes.maxIterations = o.procrustesIterations;
  p.curvatureStrength = o.adaptivityMode == 1 ? 0.0 : rho;
  // drift removal under the mean energy only (initialization): under the ensemble entropy it also
  // blocks the collective sliding a moving feature needs (box-bump 2D: first mode 61% with, 93% without)
  p.driftFree = !entropy && o.driftFreeInitialization;
  (void)entropy;
  return p;
}

}  // namespace

/// term on the first baseRows rows of each particle + weight * a term of the same kind (the
/// ensemble entropy when term uses a regularization, else the mean energy; mean model) on the
/// next normalRows (the normal log maps).
static std::shared_ptr<ShapeSpaceTerm> withNormalEntropy(std::shared_ptr<ShapeSpaceTerm> term, int baseRows,
                                                         int normalRows, double weight) {
  if (!term) return term;
  std::shared_ptr<ShapeSpaceTerm> normals;
  if (term->usesRegularization()) normals = std::make_shared<EnsembleEntropyTerm>();
  else normals = std::make_shared<MeanEnergyTerm>();
  return std::make_shared<BlockSumTerm>(baseRows + normalRows,
                                        std::vector<BlockSumTerm::Block>{{0, baseRows, term, 1.0},
                                                                         {baseRows, normalRows, normals, weight}});
}

PhaseSettings initializationPhase(const ScheduleOptions& o, const std::string& name) {
  PhaseSettings p = phaseBase(o, name, o.iterationsPerSplit, o.initialRelativeWeighting, o.useShapeStatisticsInInit,
                              o.initCriterion, 0.0);
  if (o.useShapeStatisticsInInit) p.correspondence = std::make_shared<EnsembleEntropyTerm>();
  else p.correspondence = std::make_shared<MeanEnergyTerm>();
  return p;
}

PhaseSettings adaptivityPhase(const ScheduleOptions& o) {
  PhaseSettings p = phaseBase(o, "adapt", o.iterationsPerSplit, o.initialRelativeWeighting, o.useShapeStatisticsInInit,
                              o.initCriterion, o.adaptivityStrength);
  if (o.useShapeStatisticsInInit) p.correspondence = std::make_shared<EnsembleEntropyTerm>();
  else p.correspondence = std::make_shared<MeanEnergyTerm>();
  return p;
}

std::vector<PhaseSettings> optimizationPhases(const ScheduleOptions& o, int shapes) {
  const int total = o.optimizationIterations - o.optimizationIterationsCompleted;
  const bool entropy = o.startingRegularization != o.endingRegularization;
  if (o.shapeModel == "mean") {
    PhaseSettings p = phaseBase(o, "optimize", total, o.relativeWeighting, entropy, o.optCriterion, o.adaptivityStrength);
    if (entropy) p.correspondence = std::make_shared<EnsembleEntropyTerm>(shapeModelType(o.shapeModel).make(o.shapeModelInput, shapes));
    else p.correspondence = std::make_shared<MeanEnergyTerm>();
    return {p};
  }
  // Dissertation Ch. 3 §2 / Ch. 4 §3.1: first the entropy of the total error (mean model), then
  // the entropy of the residual of the time model, on one alpha schedule over `total` iterations.
  const int meanIterations =
      std::clamp(o.meanModelIterations - o.optimizationIterationsCompleted, 0, std::max(total, 0));
  std::vector<PhaseSettings> out;
  if (meanIterations > 0) {
    PhaseSettings p = phaseBase(o, "optimize", meanIterations, o.relativeWeighting, entropy, o.optCriterion,
                                o.adaptivityStrength);
    if (entropy) p.correspondence = std::make_shared<EnsembleEntropyTerm>();
    else p.correspondence = std::make_shared<MeanEnergyTerm>();
    p.regularizationIterations = total;
    out.push_back(p);
  }
  // The time model always measures an entropy (the reference picks its correspondence mode before
  // looking at the regularization, notes §4.9); with start = end its alpha is constant.
  PhaseSettings p = phaseBase(o, "optimize_" + o.shapeModel, total - meanIterations, o.relativeWeighting, true,
                              o.optCriterion, o.adaptivityStrength);
  p.correspondence = std::make_shared<EnsembleEntropyTerm>(shapeModelType(o.shapeModel).make(o.shapeModelInput, shapes));
  p.regularizationOffset = meanIterations;
  p.regularizationIterations = total;
  out.push_back(p);
  return out;
}

PhaseSettings optimizationPhase(const ScheduleOptions& o, int shapes) { return optimizationPhases(o, shapes).back(); }

std::vector<PlannedPhase> planPhases(const ScheduleOptions& o, const std::vector<int>& start, bool initializeOnly,
                                     int shapes) {
  const int mode = o.processingMode, dps = int(o.numberOfParticles.size());
  if (int(start.size()) != dps)
    throw InvalidArgument("planPhases: " + std::to_string(start.size()) + " particle counts for " +
                          std::to_string(dps) + " domain types");
  std::vector<PlannedPhase> phases;
  std::vector<int> counts = start;
  const bool init = initializeOnly || mode >= 0;
  int round = 0;
  while (init) {
    std::vector<int> split(std::size_t(dps), 0);
    bool any = false;
    for (int d = 0; d < dps; ++d) {
      split[std::size_t(d)] = std::min(counts[std::size_t(d)], o.numberOfParticles[std::size_t(d)] - counts[std::size_t(d)]);
      counts[std::size_t(d)] += split[std::size_t(d)];
      any = any || split[std::size_t(d)] > 0;
    }
    if (!any) break;
    ++round;
    PlannedPhase ph;
    ph.settings = initializationPhase(o, "init" + std::to_string(round));
    ph.split = split;
    ph.splitRound = round;
    phases.push_back(ph);
  }
  for (int d = 0; d < dps; ++d)
    if (counts[std::size_t(d)] != o.numberOfParticles[std::size_t(d)])
      throw InvalidArgument("processing_mode " + std::to_string(mode) + " skips initialization, but the point files hold " +
                            std::to_string(counts[std::size_t(d)]) + " particles per domain, not " +
                            std::to_string(o.numberOfParticles[std::size_t(d)]));
  if (initializeOnly) return phases;
  if ((mode >= 1 || mode == -1) && o.adaptivityStrength > 0) {
    PlannedPhase ph;
    ph.settings = adaptivityPhase(o);
    phases.push_back(ph);
  }
  if ((mode >= 2 || mode == -2) && o.optimizationIterations - o.optimizationIterationsCompleted > 0) {
    for (PhaseSettings& p : optimizationPhases(o, shapes)) {
      PlannedPhase ph;
      ph.settings = std::move(p);
      phases.push_back(ph);
    }
  }
  return phases;
}

// ---- the schedule -------------------------------------------------------------------------

template <unsigned D>
double shapeSpaceUnitOf(const ParticleSystem<D>& system) {
  double logSpacing = 0;
  for (int dom = 0; dom < system.numDomains(); ++dom) logSpacing += std::log(system.domain(dom).spacing());
  double unit = std::exp(logSpacing / system.numDomains());
  bool sameSpacing = true;  // then the unit is that spacing exactly (exp(log h) may round)
  for (int dom = 1; dom < system.numDomains(); ++dom)
    sameSpacing = sameSpacing && system.domain(dom).spacing() == system.domain(0).spacing();
  if (sameSpacing) unit = system.domain(0).spacing();
  return unit;
}
template double shapeSpaceUnitOf<2>(const ParticleSystem<2>&);
template double shapeSpaceUnitOf<3>(const ParticleSystem<3>&);

template <unsigned D>
Schedule<D>::Schedule(ParticleSystem<D>& system, ScheduleOptions options, bool initializeOnly,
                      typename FeatureShapeMatrix<D>::FeatureList features)
    : system_(system), options_(std::move(options)), initializeOnly_(initializeOnly) {
  validateScheduleOptions(options_, system_.domainsPerShape());
  shapeModelType(options_.shapeModel).make(options_.shapeModelInput, system_.numShapes());  // checks its input
  for (int dom = 0; dom < system_.numDomains(); ++dom) (void)system_.domain(dom);  // every domain set
  for (int d = 0; d < system_.domainsPerShape(); ++d)
    if (system_.numParticles(d) > options_.numberOfParticles[std::size_t(d)])
      throw InvalidArgument("the particle system holds " + std::to_string(system_.numParticles(d)) +
                            " particles per domain of type " + std::to_string(d) + ", more than <number_of_particles> " +
                            std::to_string(options_.numberOfParticles[std::size_t(d)]));
  if (system_.numParticles(0) == 0) placeFirstParticles();
  // Shape-space coordinates in units of the inputs' voxel spacing (geometric mean of every
  // domain's smallest spacing): the regularization alpha and the mean-energy pull are then the
  // same for a cohort and for that cohort scaled with its images (1 mm voxels: millimetres, as in
  // the reference). docs/algorithms/optimizer.md, "Units".
  shapeSpaceUnit_ = shapeSpaceUnitOf(system_);
  positionFeatures_ = features.empty();
  if (features.empty()) features.push_back(std::make_shared<PositionFeature<D>>(1.0 / shapeSpaceUnit_));
  features_ = features;
  const int baseRows = FeatureShapeMatrix<D>::rowsOf(features);
  if (options_.normalEntropy > 0) features.push_back(std::make_shared<NormalLogMapFeature<D>>(options_.normalEntropyScale));
  optimizer_ = std::make_unique<Optimizer<D>>(system_, options_.optimizer, features);
  std::vector<int> counts;
  for (int d = 0; d < system_.domainsPerShape(); ++d) counts.push_back(system_.numParticles(d));
  phases_ = planPhases(options_, counts, initializeOnly_, system_.numShapes());  // the model sees the run's shapes
  if (options_.normalEntropy > 0)
    for (auto& ph : phases_)
      ph.settings.correspondence =
          withNormalEntropy(ph.settings.correspondence, baseRows, int(D) - 1, options_.normalEntropy);
  progress_.phaseSeconds.assign(phases_.size(), 0.0);
  progress_.phaseCoverage.assign(phases_.size(), 0.0);
  progress_.phaseCoverageMean.assign(phases_.size(), 0.0);
}

template <unsigned D>
void Schedule<D>::setDomainNames(std::vector<std::string> names) {
  if (int(names.size()) != system_.numDomains())
    throw InvalidArgument("setDomainNames: " + std::to_string(names.size()) + " names for " +
                          std::to_string(system_.numDomains()) + " domains");
  names_ = std::move(names);
}

template <unsigned D>
std::string Schedule<D>::nameOf(int dom) const {
  return names_.empty() ? "domain " + std::to_string(dom) : names_[std::size_t(dom)];
}

template <unsigned D>
long Schedule<D>::plannedIterations() const {
  long n = 0;
  for (const auto& ph : phases_) n += ph.settings.iterations;
  return n;
}

template <unsigned D>
int Schedule<D>::shapeModelPhase() const {
  const std::string modelPhase = options_.shapeModel == "mean" ? "optimize" : "optimize_" + options_.shapeModel;
  for (std::size_t pi = 0; pi < phases_.size(); ++pi)
    if (phases_[pi].settings.name == modelPhase) return int(pi);
  return -1;
}

template <unsigned D>
FittedShapeModel Schedule<D>::fitShapeModel() const {
  FeatureShapeMatrix<D> Y(features_);
  Y.build(system_);
  FittedShapeModel f;
  f.model = shapeModelType(options_.shapeModel).make(options_.shapeModelInput, system_.numShapes());
  const std::vector<double> state = shapeModelState();
  if (!state.empty()) f.model->setState(state);  // a warm-started model continues from the run's fit
  f.shapes = Y.matrix();
  f.model->residuals(f.shapes, f.residuals);
  return f;
}

template <unsigned D>
std::vector<double> Schedule<D>::shapeModelState() const {
  const int pi = shapeModelPhase();
  if (pi < 0 || !phases_[std::size_t(pi)].settings.correspondence) return {};
  const ShapeModel* m = phases_[std::size_t(pi)].settings.correspondence->shapeModel();
  return m ? m->state() : std::vector<double>();
}

template <unsigned D>
void Schedule<D>::setShapeModelState(const std::vector<double>& state) {
  const int pi = shapeModelPhase();
  if (pi < 0 || !phases_[std::size_t(pi)].settings.correspondence) return;
  if (ShapeModel* m = phases_[std::size_t(pi)].settings.correspondence->shapeModel()) m->setState(state);
}

template <unsigned D>
const std::vector<std::vector<PointD<D>>>& Schedule<D>::surfaceSamples() {
  if (samples_.empty()) {
    samples_.resize(std::size_t(system_.numDomains()));
#pragma omp parallel for schedule(dynamic, 1)
    for (int dom = 0; dom < system_.numDomains(); ++dom)
      samples_[std::size_t(dom)] = system_.domain(dom).surfaceSamples(std::size_t(options_.coverageSamples));
  }
  return samples_;
}

template <unsigned D>
void Schedule<D>::placeFirstParticles() {
  if (options_.initialAlignment && options_.procrustesInterval > 0 && options_.procrustesRotationTranslation &&
      system_.numShapes() >= 2)
    placeAlignedFirstParticles();
  else
    system_.initializeSingleParticle();
}

template <unsigned D>
void Schedule<D>::placeAlignedFirstParticles() {
  const int N = system_.numShapes(), dps = system_.domainsPerShape();
  constexpr std::size_t kSamples = 3000;
  std::vector<std::vector<PointD<D>>> samples(std::size_t(system_.numDomains()));
#pragma omp parallel for schedule(dynamic, 1)
  for (int dom = 0; dom < system_.numDomains(); ++dom)
    samples[std::size_t(dom)] = system_.domain(dom).surfaceSamples(kSamples);
  std::vector<PositionsD<D>> perShape(static_cast<std::size_t>(N));
  for (int sh = 0; sh < N; ++sh) {
    std::size_t rows = 0;
    for (int d = 0; d < dps; ++d) rows += samples[std::size_t(system_.domainIndex(sh, d))].size();
    PositionsD<D>& P = perShape[std::size_t(sh)];
    P.resize(Eigen::Index(rows), int(D));
    Eigen::Index r = 0;
    for (int d = 0; d < dps; ++d)
      for (const auto& q : samples[std::size_t(system_.domainIndex(sh, d))])
        P.row(r++) = applyTransform<D>(system_.prefixTransform(sh), q).transpose();
    if (P.rows() < Eigen::Index(D + 1))
      throw InvalidArgument(nameOf(system_.domainIndex(sh, 0)) + ": too few valid surface points to align the shape");
  }
  const SurfaceAlignmentResult<D> al = alignSurfaces<D>(perShape, options_.procrustesScaling);
  double worst = 0;
  for (int sh = 0; sh < N; ++sh) {
    system_.setProcrustesTransform(sh, al.toReference[std::size_t(sh)]);
    worst = std::max(worst, al.rms[std::size_t(sh)]);
    const MatrixD<D> A = al.toReference[std::size_t(sh)].template topLeftCorner<int(D), int(D)>();
    const double sc = similarityScale<D>(A);
    const std::string name = nameOf(system_.domainIndex(sh, 0));
    log::debug(name + ": aligned by " + formatDouble(rotationDegrees<D>(A)) + " degrees, scale " +
               formatDouble(sc) + ", RMS " + formatDouble(al.rms[std::size_t(sh)]));
    if (!al.converged[std::size_t(sh)]) {
      log::warning(name + ": initial surface alignment did not converge in " +
                   std::to_string(al.iterations[std::size_t(sh)]) + " iterations");
      issues_.push_back({"initial_alignment", name, al.iterations[std::size_t(sh)]});
    }
  }
  log::info("initial alignment: largest RMS surface distance to the first shape " + formatDouble(worst));
  // First particle: shape 0's usual one; on every other shape the surface point nearest to its
  // image under the alignment.
  std::vector<PositionsD<D>> first(std::size_t(system_.numDomains()), PositionsD<D>(1, int(D)));
  for (int d = 0; d < dps; ++d) {
    const int dom0 = system_.domainIndex(0, d);
    const PointD<D> p0 = system_.domain(dom0).firstParticle();
    const PointD<D> w0 = applyTransform<D>(system_.localToWorld(0), p0);
    first[std::size_t(dom0)].row(0) = p0.transpose();
    for (int sh = 1; sh < N; ++sh) {
      const int dom = system_.domainIndex(sh, d);
      const TransformD<D> toLocal = system_.localToWorld(sh).inverse();
      const PointD<D> target = applyTransform<D>(toLocal, w0);
      const auto& cand = samples[std::size_t(dom)];
      if (cand.empty()) throw InvalidArgument(nameOf(dom) + ": no valid surface point for the first particle");
      const detail::SampleIndex<D> index(cand);
      first[std::size_t(dom)].row(0) = index.points.row(index.nearest(target));
    }
  }
  system_.setAllLocalPositions(first);
}

template <unsigned D>
void Schedule<D>::splitFor(const PlannedPhase& ph) {
  for (int d = 0; d < system_.domainsPerShape(); ++d) {
    const int count = std::size_t(d) < ph.split.size() ? ph.split[std::size_t(d)] : 0;
    if (count <= 0) continue;
    const int n = system_.numParticles(d);
    const SplitReport rep = options_.splitPlacement == 1
                                ? coverageSplit<D>(system_, d, count, surfaceSamples())
                                : consensusSplit<D>(system_, d, count, options_.randomSeed, options_.splitOffset);
    if (rep.fallbacks > 0)
      log::info("split " + std::to_string(ph.splitRound) + ": " + std::to_string(rep.fallbacks) +
                " new particles needed a fallback placement");
    auto& st = optimizer_->state();
    for (int sh = 0; sh < system_.numShapes(); ++sh) {  // children inherit their parent's sigma
      auto& sg = st.sigma[std::size_t(system_.domainIndex(sh, d))];
      sg.resize(std::size_t(n + count), 0.0);
      for (int j = 0; j < count; ++j) sg[std::size_t(n + j)] = sg[std::size_t(j)];
    }
  }
}

template <unsigned D>
void Schedule<D>::restore(const ScheduleProgress& progress, const OptimizerState& state) {
  if (progress.phaseIndex < 0 || progress.phaseIndex > int(phases_.size()))
    throw InvalidArgument("phase " + std::to_string(progress.phaseIndex) + " is not in this run's schedule (" +
                          std::to_string(phases_.size()) + " phases)");
  progress_ = progress;
  progress_.phaseSeconds.resize(phases_.size(), 0.0);
  progress_.phaseCoverage.resize(phases_.size(), 0.0);
  progress_.phaseCoverageMean.resize(phases_.size(), 0.0);
  optimizer_->state() = state;
}

template <unsigned D>
ScheduleResult Schedule<D>::run(const Callbacks& cb, int endPhase) {
  ScheduleResult result;
  const int end = endPhase >= 0 ? std::min(endPhase, int(phases_.size())) : int(phases_.size());
  for (int pi = progress_.phaseIndex; pi < end; ++pi) {
    PlannedPhase& ph = phases_[std::size_t(pi)];
    progress_.phaseIndex = pi;
    if (!progress_.inPhase) {
      splitFor(ph);
      optimizer_->startPhase(ph.settings);
      progress_.inPhase = true;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double secondsBefore = progress_.phaseSeconds[std::size_t(pi)];
    bool stop = false;
    optimizer_->run(ph.settings, [&](const IterationRecord& rec) {
      result.last = rec;
      ++progress_.totalIterations;
      if (rec.procrustesRan && !rec.procrustesConverged) {
        if (progress_.procrustesNotConverged++ == 0) progress_.procrustesNotConvergedPhase = rec.phase;
      }
      progress_.phaseSeconds[std::size_t(pi)] =
          secondsBefore + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (cb.iteration && !cb.iteration(pi, rec)) {
        stop = true;
        return false;
      }
      return true;
    });
    if (stop) {
      result.interrupted = true;
      break;
    }
    const CoverageReport cov = measureCoverage<D>(system_, surfaceSamples());
    progress_.phaseCoverage[std::size_t(pi)] = cov.worst;
    progress_.phaseCoverageMean[std::size_t(pi)] = cov.mean;
    log::info(ph.settings.name + ": coverage " + formatDouble(cov.worst) + " mean spacings (worst: " +
              nameOf(std::max(cov.worstDomain, 0)) + "), mean " + formatDouble(cov.mean));
    progress_.phaseIndex = pi + 1;
    progress_.inPhase = false;
    if (cb.phaseEnd) {
      PhaseReport rep{ph.settings.name, ph.settings.iterations, progress_.phaseSeconds[std::size_t(pi)], cov.worst,
                      cov.mean, cov.worstDomain};
      cb.phaseEnd(pi, rep);
    }
  }
  for (std::size_t pi = 0; pi < phases_.size(); ++pi) {
    PhaseReport rep;
    rep.name = phases_[pi].settings.name;
    rep.iterations = phases_[pi].settings.iterations;
    rep.seconds = progress_.phaseSeconds[pi];
    rep.coverage = progress_.phaseCoverage[pi];
    rep.coverageMean = progress_.phaseCoverageMean[pi];
    result.phases.push_back(rep);
  }
  result.notConverged = issues_;
  if (progress_.procrustesNotConverged > 0) {
    log::warning("Procrustes did not converge in " + std::to_string(progress_.procrustesNotConverged) +
                 " alignments (first in phase " + progress_.procrustesNotConvergedPhase + ")");
    result.notConverged.push_back(
        {"procrustes", progress_.procrustesNotConvergedPhase, int(progress_.procrustesNotConverged)});
  }
  return result;
}

template class Schedule<2>;
template class Schedule<3>;

}  // namespace pssm
