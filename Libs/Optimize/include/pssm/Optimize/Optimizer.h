#pragma once
// Adaptive Gauss-Seidel optimization of a particle system (reference notes §4.5, §4.6;
// docs/algorithms/optimizer.md). One iteration:
//   1. before the sweeps (serial, deterministic): Procrustes every procrustesInterval
//      iterations; the shape matrix and the correspondence term -> a fixed gradient and a
//      quadratic step model per particle;
//   2. per shape in parallel (OpenMP), per particle in order (Gauss-Seidel: moves are seen at
//      once): adaptive sigma and the surface-entropy gradient, plus weight * correspondence,
//      projected on the tangent plane; adaptive step with energy check; the domain's move() keeps
//      the particle on the surface, inside the image and on the allowed side of constraints.
// Shapes never read each other's particles during a sweep, so the result is identical for any
// thread count.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pssm/Optimize/CorrespondenceFeatures.h"
#include "pssm/Optimize/ShapeSpaceTerms.h"
#include "pssm/Optimize/SurfaceEntropy.h"

namespace pssm {

/// One phase (a split round, adaptivity, optimization): what the iterations of run() use.
/// The defaults are those of the optimization phase of the default schedule
/// (optimizationPhase(ScheduleOptions{}) in Schedule.h; a test compares them), except that
/// `correspondence` is null: a phase built by hand samples only until a term is given.
struct PhaseSettings {
  std::string name = "optimize";
  int iterations = 2000;                 ///< iterations of the phase (t = 0 .. iterations-1)
  double weight = 1.0;                   ///< w in gradient = sampling + w * correspondence
  std::shared_ptr<ShapeSpaceTerm> correspondence;  ///< null: sampling only
  double startRegularization = 1000, endRegularization = 1;  ///< alpha schedule (regularizationAt)
  int regularizationInterval = 1;
  /// The alpha schedule spans regularizationIterations iterations (0: this phase's) and this
  /// phase starts at its iteration regularizationOffset: phases that split one optimization (mean
  /// model, then a time model) continue one schedule.
  int regularizationOffset = 0, regularizationIterations = 0;
  /// early stop: relative energy change < criterion and mean move < sqrt(criterion) mean sigma,
  /// both for more than `patience` consecutive iterations (criterion 0: never)
  double criterion = 1e-6;
  int patience = 10;
  int procrustesInterval = 3;            ///< 0: never
  ProcrustesOptions procrustes = defaultPhaseProcrustes();
  double curvatureStrength = 0;          ///< rho of the curvature scaling (0: off)
  /// Remove the ensemble's collective tangential drift from the correspondence gradient
  /// (Optimizer::removeCollectiveDrift): the term then only changes particles relative to each other.
  bool driftFree = false;

  /// Procrustes as the schedule runs it: similarity, and only from 10 particles per shape on.
  static ProcrustesOptions defaultPhaseProcrustes() {
    ProcrustesOptions p;
    p.minimumPoints = 10;
    return p;
  }
};

/// Throws InvalidArgument naming the phase and the field (negative iterations or weight, a
/// regularization <= 0 for a term that uses one, ...). Optimizer::startPhase calls it.
void validatePhaseSettings(const PhaseSettings& phase);

/// Everything the optimizer carries between iterations (checkpointed for --resume).
struct OptimizerState {
  int iteration = 0;                          ///< next iteration of the current phase
  std::vector<std::vector<double>> sigma;     ///< per domain, per particle (0 = unknown)
  std::vector<std::vector<double>> timeStep;  ///< per domain, per particle
  std::vector<double> maxTime, minTime;       ///< per domain
  std::vector<double> curvatureLow, curvatureHigh;  ///< per domain: kappa range (mean -/+ 2 std)
  double previousEnergy = 0;
  bool havePreviousEnergy = false;
  int saturation = 0;                         ///< consecutive iterations below the criterion
};

/// What one iteration did (the energy log row).
struct IterationRecord {
  std::string phase;
  int iteration = 0;
  double samplingEnergy = 0;        ///< sum over particles of E_i at the start of their update
  double correspondenceEnergy = 0;  ///< the shape-space term's energy before the sweeps
  double totalEnergy = 0;           ///< sampling + weight * correspondence
  double alpha = 0;                 ///< regularization used (0 when the term has none)
  double meanStep = 0;              ///< mean length of the accepted moves
  long rejected = 0;                ///< moves the domain refused (constraints, bounds, projection)
  bool procrustesRan = false;       ///< Procrustes aligned the shapes before this iteration
  bool procrustesConverged = true;  ///< ... and its iteration converged
  bool converged = false;           ///< the early-stop criterion fired after this iteration
  double meanSigma = 0;             ///< mean kernel width of the particles updated
  long updates = 0;                 ///< particle updates (free particles visited)
  long intrinsicUpdates = 0;        ///< of those, updates with the domain's intrinsic (geodesic) distance
};

struct OptimizerOptions {
  SurfaceEntropyOptions sampling;
  double neighborhoodToSigma = 3.0;   ///< neighbourhood radius = this * sigma
  double maxRadiusFactor = 1.0;       ///< max radius = this * largest domain extent
  double flatCutoff = 0.3;            ///< angular weight cutoff
  double virtualParticleWeight = 1.0; ///< weight of the constraint (virtual) particles
  double timeStepFactor = 1.1;        ///< step growth/shrink factor
  int maxStepTrials = 60;
  bool sufficientDecrease = true;     ///< unit-free steps with an Armijo test (false: the reference's rule)
  double armijo = 0.5;                ///< c of the sufficient-decrease test
  double backtrackFactor = 0.5;       ///< t multiplier after a refused step
  double maxTimeStep = 10.0;          ///< ceiling of the dimensionless time step
  double minTimeStep = 1e-6;          ///< floor of the dimensionless time step
};

template <unsigned D>
class Optimizer {
public:
  using Observer = std::function<bool(const IterationRecord&)>;  ///< return false to stop

  Optimizer(ParticleSystem<D>& system, OptimizerOptions options = {},
            typename FeatureShapeMatrix<D>::FeatureList features = {});

  /// Check the phase (validatePhaseSettings), then reset the per-phase state (time steps 1,
  /// sigma kept) for the current particle counts and the curvature range of the current
  /// positions. Call before a phase (not when resuming).
  void startPhase(const PhaseSettings& phase);
  /// Run iterations state().iteration .. phase.iterations-1 (or until the criterion fires or the
  /// observer returns false). Returns the number of iterations run.
  int run(const PhaseSettings& phase, const Observer& observer = {});

  OptimizerState& state() { return state_; }
  const OptimizerState& state() const { return state_; }
  ParticleSystem<D>& system() { return system_; }

  /// alpha used at iteration t of `phase` (0 when the term has no regularization).
  static double alphaAt(const PhaseSettings& phase, int t);

private:
  struct ShapeSlot {
    double energy = 0, stepSum = 0, sigmaSum = 0;
    long moved = 0, rejected = 0, visited = 0, intrinsic = 0;
  };
  void ensureStateSizes();
  void beforeIteration(const PhaseSettings& phase, int t, IterationRecord& rec);
  void removeCollectiveDrift(int rowsPer);
  void sweepShape(int shape, const PhaseSettings& phase, ShapeSlot& slot);
  double maxRadius(int dom) const;

  ParticleSystem<D>& system_;
  OptimizerOptions options_;
  FeatureShapeMatrix<D> features_;
  OptimizerState state_;
  // correspondence of the current iteration, per domain, per particle
  std::vector<std::vector<PointD<D>>> corrGradient_;
  std::vector<std::vector<MatrixD<D>>> corrModel_;  // h * J^T J
  ShapeSpaceEvaluation eval_;
};

extern template class Optimizer<2>;
extern template class Optimizer<3>;

}  // namespace pssm
