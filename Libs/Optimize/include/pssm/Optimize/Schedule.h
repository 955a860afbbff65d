#pragma once
// The optimization plan as a library class (reference notes §1.3, §4.10; docs/algorithms/optimizer.md,
// "Schedule"): initialization rounds that split every domain type up to its particle count
// (any count: a round adds min(n, target - n)), the adaptivity phase, the optimization phase with
// the ensemble entropy of a shape model, each run by one Optimizer with sigma inherited by the
// children of a split. It works on an in-memory ParticleSystem whose domains are set; it reads
// and writes no files. Checkpoints, energy logs, progress and particle files are the caller's,
// through the callbacks (pssm-optimize's file layer, OptimizeRun.cxx, is one such caller).
//
//   ParticleSystem<3> system(shapes, 1);
//   for (int dom = 0; dom < shapes; ++dom) system.setDomain(dom, makeMyDomain(dom));
//   ScheduleOptions o;  o.numberOfParticles = {128};
//   Schedule<3> schedule(system, o);
//   schedule.run();  // system now holds the optimized particles
//
// Every field of ScheduleOptions (and of the OptimizerOptions inside) has exactly one default,
// the parameter table's (pssm/Optimize/OptimizeParameters.h; a test compares them).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pssm/Optimize/Optimizer.h"
#include "pssm/Optimize/ShapeModelRegistry.h"

namespace pssm {

struct ScheduleOptions {
  std::vector<int> numberOfParticles;  ///< per domain type (<number_of_particles>); required
  int processingMode = 3;              ///< >= 0 initialize; >= 1 or -1 adapt; >= 2 or -2 optimize
  int adaptivityMode = 0;              ///< 1: no curvature scaling
  double adaptivityStrength = 0.0;
  int optimizationIterations = 2000;
  int optimizationIterationsCompleted = 0;
  int iterationsPerSplit = 1000;
  double initCriterion = 1e-6, optCriterion = 1e-6;
  int earlyStopPatience = 10;          ///< the criterion must hold for more than this many iterations
  bool useShapeStatisticsInInit = false;
  int procrustesInterval = 3;
  bool procrustesScaling = true;
  bool procrustesRotationTranslation = true;
  int procrustesMinimumPoints = 10;    ///< Procrustes waits until a shape has this many particles
  double procrustesTolerance = 1e-10;  ///< relative decrease of the GPA sum of squares that stops it
  int procrustesIterations = 100;      ///< most GPA iterations per alignment
  bool initialAlignment = false;       ///< ICP pre-alignment (only when the system has no particles)
  int splitPlacement = 1;              ///< 0: consensus split next to the parent, 1: coverage split
  double splitOffset = 1.0;            ///< consensus split: child offset in voxels of the smallest spacing
  double relativeWeighting = 1.0, initialRelativeWeighting = 0.05;
  double startingRegularization = 1000.0, endingRegularization = 1.0;
  int recomputeRegularizationInterval = 1;
  bool driftFreeInitialization = true; ///< remove the collective drift under the mean energy
  unsigned long long randomSeed = 1;
  int coverageSamples = 20000;         ///< surface samples per domain for the coverage split and figure
  std::string shapeModel = "mean";     ///< registry name (pssm/Optimize/ShapeModelRegistry.h)
  /// Shape model other than "mean": the first this many optimization iterations (counted like
  /// optimization_iterations, from 0) minimise the entropy of the total error (mean model, phase
  /// "optimize"); the rest use the shape model (phase "optimize_<model>"). 0: the reference's
  /// schedule (the split rounds are the mean-model stage; docs/algorithms/time-models.md).
  int meanModelIterations = 0;
  ShapeModelInput shapeModelInput;     ///< per-shape data of the shape model (covariates, subjects)
  /// Weight of the surface-normal entropy H(V) (dissertation Ch. 5 eq. 5; 0: off): every phase's
  /// correspondence term becomes E(features) + normalEntropy * E(log maps of the normals at their
  /// per-particle Frechet mean), the second a term of the same kind (mean energy or ensemble
  /// entropy, mean model) on NormalLogMapFeature rows. docs/algorithms/normal-entropy.md.
  double normalEntropy = 0.0;
  double normalEntropyScale = 10.0;    ///< feature units per radian of those log maps
  OptimizerOptions optimizer;
};

/// Throws InvalidArgument naming the option's tag ("<armijo> must be in (0, 1), got 2") when an
/// option is out of range, or when numberOfParticles does not have domainsPerShape entries.
void validateScheduleOptions(const ScheduleOptions& options, int domainsPerShape);

/// One phase of the plan.
struct PlannedPhase {
  PhaseSettings settings;
  std::vector<int> split;  ///< per domain type: particles to add before the phase
  int splitRound = 0;      ///< > 0: an initialization round
};

/// The settings of a phase of `options` (the initialization rounds and adaptivity use the
/// initial weight and the mean energy unless use_shape_statistics_in_init; optimization uses the
/// ensemble entropy of the shape model whenever the regularization decays).
PhaseSettings initializationPhase(const ScheduleOptions& options, const std::string& name);
PhaseSettings adaptivityPhase(const ScheduleOptions& options);
/// The optimization phases: one, "optimize", for the mean model; for another shape model the
/// mean-model phase "optimize" (when meanModelIterations exceeds the completed iterations) and
/// "optimize_<model>", which share one regularization schedule over the optimization iterations.
/// `shapes`: the run's shape count, checked by the shape model against its input (0: unchecked).
std::vector<PhaseSettings> optimizationPhases(const ScheduleOptions& options, int shapes = 0);
/// The last of optimizationPhases(options) (the shape model's phase).
PhaseSettings optimizationPhase(const ScheduleOptions& options, int shapes = 0);

/// The whole plan for systems that start with `counts` particles per domain type. Throws
/// InvalidArgument when the processing mode skips initialization but counts are not the targets.
std::vector<PlannedPhase> planPhases(const ScheduleOptions& options, const std::vector<int>& counts,
                                     bool initializeOnly = false, int shapes = 0);

/// What a phase ended with.
struct PhaseReport {
  std::string name;
  int iterations = 0;       ///< planned iterations
  double seconds = 0;
  double coverage = 0;      ///< worst domain's coverage at the phase's end (pssm/Optimize/Coverage.h)
  double coverageMean = 0;
  int coverageDomain = -1;  ///< the worst domain
};

/// Where a schedule stands (checkpointed with the optimizer state for --resume).
struct ScheduleProgress {
  int phaseIndex = 0;       ///< the phase to run (or continue) next
  bool inPhase = false;     ///< phaseIndex was started (split done, optimizer state belongs to it)
  long totalIterations = 0;
  std::vector<double> phaseSeconds, phaseCoverage, phaseCoverageMean;  ///< per phase
  long procrustesNotConverged = 0;          ///< Procrustes alignments that did not converge
  std::string procrustesNotConvergedPhase;  ///< the phase of the first
};

/// A convergence status that did not hold (reported in the run summary).
struct ConvergenceIssue {
  std::string what;    ///< "procrustes", "initial_alignment", ...
  std::string detail;  ///< the shape or phase
  int count = 0;       ///< how many times
};

/// A shape model fitted on a shape matrix (Schedule::fitShapeModel).
struct FittedShapeModel {
  std::shared_ptr<ShapeModel> model;
  Matrix shapes;     ///< Y: rows = features, one column per shape (the term's units)
  Matrix residuals;  ///< R = Y - model(Y)
};

struct ScheduleResult {
  std::vector<PhaseReport> phases;
  IterationRecord last;      ///< the last iteration run
  bool interrupted = false;  ///< a callback returned false
  std::vector<ConvergenceIssue> notConverged;
};

/// Shape-space unit of a system: the geometric mean of its domains' smallest spacings (exactly
/// that spacing when all are equal). docs/algorithms/optimizer.md, "Units".
template <unsigned D>
double shapeSpaceUnitOf(const ParticleSystem<D>& system);

template <unsigned D>
class Schedule {
public:
  struct Callbacks {
    /// After every iteration (phase index, record); return false to stop the run there.
    std::function<bool(int, const IterationRecord&)> iteration;
    /// After a phase has run to its end (phase index, report).
    std::function<void(int, const PhaseReport&)> phaseEnd;
  };

  /// The system's domains must be set. Without particles, the schedule places the first ones
  /// (initial alignment when asked for and possible, else each domain's firstParticle()); with
  /// particles it starts from them. Features empty: positions in units of the domains' spacing
  /// (the geometric mean of their spacings; docs/algorithms/optimizer.md, "Units").
  /// Validates the options (validateScheduleOptions) and the system against them.
  Schedule(ParticleSystem<D>& system, ScheduleOptions options, bool initializeOnly = false,
           typename FeatureShapeMatrix<D>::FeatureList features = {});

  /// Names for log messages, one per domain (default "domain <k>").
  void setDomainNames(std::vector<std::string> names);

  const ScheduleOptions& options() const { return options_; }
  const std::vector<PlannedPhase>& phases() const { return phases_; }
  long plannedIterations() const;
  /// The shape-space unit of the default position feature (length per feature unit).
  double shapeSpaceUnit() const { return shapeSpaceUnit_; }

  /// Run from progress() to the end (or until a callback stops it). endPhase >= 0: stop before
  /// that phase (progress() then stands at its start; restore() elsewhere continues from there).
  ScheduleResult run(const Callbacks& callbacks = {}, int endPhase = -1);

  const ScheduleProgress& progress() const { return progress_; }
  /// Continue a run: progress and optimizer state as they were saved (positions and transforms
  /// are the system's, set by the caller).
  void restore(const ScheduleProgress& progress, const OptimizerState& state);
  Optimizer<D>& optimizer() { return *optimizer_; }
  const Optimizer<D>& optimizer() const { return *optimizer_; }
  ParticleSystem<D>& system() { return system_; }

  /// Whether the plan has a phase that optimizes with the shape model (options().shapeModel).
  bool hasShapeModelPhase() const { return shapeModelPhase() >= 0; }
  /// The index of that phase, -1 when none. The phases before it do not depend on the shape
  /// model's input (covariates, subjects): pssm-permute runs them once for every permutation.
  int shapeModelPhase() const;
  /// The shape model of options() fitted on the system's current particles, on the shape matrix
  /// as the optimization's correspondence term sees it (rows = features, one column per shape;
  /// with the default position feature: world coordinates / shapeSpaceUnit()). A fresh model
  /// from the registry, so the fit is the same whether the run was resumed or not.
  FittedShapeModel fitShapeModel() const;
  /// The state of the shape-model phase's model (ShapeModel::state: the warm-started EM's
  /// variances; empty for stateless models or before the phase ran), for checkpoints; set it back
  /// with setShapeModelState after restore(). fitShapeModel() starts from it.
  std::vector<double> shapeModelState() const;
  void setShapeModelState(const std::vector<double>& state);
  /// True when the features are the default positions (then shape-space = world / shapeSpaceUnit()).
  bool positionFeatures() const { return positionFeatures_; }

  /// Surface samples of every domain (computed once): coverage split and coverage figure.
  const std::vector<std::vector<PointD<D>>>& surfaceSamples();
  /// Use these samples (another schedule's surfaceSamples() on the same domains) instead.
  void setSurfaceSamples(std::vector<std::vector<PointD<D>>> samples) { samples_ = std::move(samples); }

private:
  void placeFirstParticles();
  void placeAlignedFirstParticles();
  void splitFor(const PlannedPhase& phase);
  std::string nameOf(int dom) const;

  ParticleSystem<D>& system_;
  ScheduleOptions options_;
  bool initializeOnly_;
  double shapeSpaceUnit_ = 1.0;
  typename FeatureShapeMatrix<D>::FeatureList features_;
  bool positionFeatures_ = false;
  std::unique_ptr<Optimizer<D>> optimizer_;
  std::vector<PlannedPhase> phases_;
  ScheduleProgress progress_;
  std::vector<std::string> names_;
  std::vector<std::vector<PointD<D>>> samples_;
  std::vector<ConvergenceIssue> issues_;
};

extern template class Schedule<2>;
extern template class Schedule<3>;

}  // namespace pssm
