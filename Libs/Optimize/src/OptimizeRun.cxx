#include "pssm/Optimize/OptimizeRun.h"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "PointGrid.h"
#include "RunOutputs.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Progress.h"
#include "pssm/Common/Threads.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/Checkpoint.h"
#include "pssm/Optimize/ConsensusSplit.h"
#include "pssm/Optimize/Coverage.h"
#include "pssm/Optimize/SurfaceAlignment.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

namespace fs = std::filesystem;

namespace pssm {

std::string inputStem(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  for (const char* ext : {".nii.gz", ".nrrd", ".nhdr", ".nii", ".mha", ".mhd", ".vtk", ".ply"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0)
      return name.substr(0, name.size() - e.size());
  }
  return fs::path(name).stem().string();
}

namespace {

struct PlannedPhase {
  PhaseSettings settings;
  std::vector<int> split;  // per domain type: particles to split before the phase
  int splitRound = 0;      // > 0: an initialization round
};

template <unsigned D>
class Run {
public:
  Run(const OptimizeSettings& s, const Parameters& p, const RunOptions& o) : s_(s), params_(p), opt_(o) {}
  RunSummary execute();

private:
  void setup();
  void plan();
  void placeAlignedFirstParticles();
  /// Surface samples of every domain for the coverage split and the coverage figure (computed once).
  const std::vector<std::vector<PointD<D>>>& surfaceSamples() {
    if (surfaceSamples_.empty()) {
      surfaceSamples_.resize(std::size_t(system_->numDomains()));
#pragma omp parallel for schedule(dynamic, 1)
      for (int dom = 0; dom < system_->numDomains(); ++dom)
        surfaceSamples_[std::size_t(dom)] = system_->domain(dom).surfaceSamples(20000);
    }
    return surfaceSamples_;
  }
  std::vector<std::vector<PointD<D>>> surfaceSamples_;
  CheckpointData snapshot(int phaseIndex) const;
  void restore(const CheckpointData& c);
  std::string checkpointPath() const { return (fs::path(s_.outputDir) / "checkpoint.bin").string(); }
  void saveCheckpoint(int phaseIndex) const {
    const CheckpointData c = snapshot(phaseIndex);
    writeCheckpoint(checkpointPath(), c);
    if (s_.keepCheckpoints)
      writeCheckpoint((fs::path(s_.outputDir) / ("checkpoint_" + std::to_string(totalIterations_) + ".bin")).string(), c);
  }
  PhaseSettings phaseBase(const std::string& name, int iterations, double weight, bool entropy, double crit,
                          double rho) const;

  const OptimizeSettings& s_;
  const Parameters& params_;
  RunOptions opt_;
  std::unique_ptr<ParticleSystem<D>> system_;
  std::unique_ptr<Optimizer<D>> optimizer_;
  std::vector<PlannedPhase> phases_;
  std::vector<std::string> logRows_;
  std::vector<double> phaseSeconds_;
  std::vector<double> phaseCoverage_, phaseCoverageMean_;
  long totalIterations_ = 0;
  double shapeSpaceUnit_ = 1.0;
};

template <unsigned D>
void Run<D>::setup() {
  const int dps = s_.domainsPerShape, N = s_.numberOfShapes();
  system_ = std::make_unique<ParticleSystem<D>>(N, dps);
  for (int dom = 0; dom < s_.totalDomains(); ++dom) {
    auto domain = std::make_shared<ImplicitSurfaceDomain<D>>(s_.inputs[std::size_t(dom)]);
    ConstraintSet<D> cs;
    const auto& planes = s_.planes[std::size_t(dom)];
    const auto& spheres = s_.spheres[std::size_t(dom)];
    if constexpr (D == 3) {
      for (const auto& p : planes) cs.planes.push_back(PlaneConstraint<3>::fromPointNormal(p.point, p.normal));
      for (const auto& sp : spheres) cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius(sp.center, sp.radius));
    } else if (!planes.empty() || !spheres.empty()) {
      throw InvalidArgument(s_.inputs[std::size_t(dom)] + ": cutting planes and spheres need 3D distance transforms");
    }
    domain->setConstraints(cs);
    system_->setDomain(dom, domain);
  }
  auto perShape = [&](const std::string& file, const char* what) {
    std::vector<Matrix4> T = readTransformFile(file);
    if (int(T.size()) != N && int(T.size()) != s_.totalDomains())
      throw InvalidArgument(file + ": " + std::to_string(T.size()) + " transforms; " + what + " needs one per shape (" +
                            std::to_string(N) + ") or per domain (" + std::to_string(s_.totalDomains()) + ")");
    std::vector<TransformD<D>> out;
    for (int sh = 0; sh < N; ++sh) out.push_back(detail::fromMatrix4<D>(T[std::size_t(int(T.size()) == N ? sh : sh * dps)]));
    return out;
  };
  if (!s_.prefixTransformFile.empty()) {
    auto T = perShape(s_.prefixTransformFile, "<prefix_transform_file>");
    for (int sh = 0; sh < N; ++sh) system_->setPrefixTransform(sh, T[std::size_t(sh)]);
  }
  if (!s_.transformFile.empty()) {
    auto T = perShape(s_.transformFile, "<transform_file>");
    for (int sh = 0; sh < N; ++sh) system_->setProcrustesTransform(sh, T[std::size_t(sh)]);
  }
  if (!s_.pointFiles.empty()) {
    std::vector<PositionsD<D>> pos;
    for (const auto& f : s_.pointFiles) pos.push_back(readParticles(f, int(D)));
    for (int dom = 0; dom < s_.totalDomains(); ++dom)
      if (pos[std::size_t(dom)].rows() > s_.numberOfParticles[std::size_t(dom % dps)])
        throw InvalidArgument(s_.pointFiles[std::size_t(dom)] + ": " + std::to_string(pos[std::size_t(dom)].rows()) +
                              " particles, more than <number_of_particles> " +
                              std::to_string(s_.numberOfParticles[std::size_t(dom % dps)]));
    for (int d : s_.fixedDomains) system_->setDomainFixed(d, true);
    system_->setAllLocalPositions(pos);
  } else if (s_.initialAlignment && s_.transformFile.empty() && s_.procrustesInterval > 0 &&
             s_.procrustesRotationTranslation && N >= 2) {
    placeAlignedFirstParticles();
  } else {
    system_->initializeSingleParticle();
  }
  for (const auto& [dom, i] : s_.fixedLandmarks) {
    if (i < 0 || i >= system_->numParticles(system_->typeOf(dom)))
      throw InvalidArgument("<fixed_landmarks>: domain " + std::to_string(dom) + " has no particle " + std::to_string(i));
    system_->setParticleFixed(dom, i, true);
  }
  OptimizerOptions oo;
  // Shape-space coordinates in units of the inputs' voxel spacing (geometric mean of every
  // domain's smallest spacing): the regularization alpha and the mean-energy pull are then the
  // same for a cohort and for that cohort scaled with its images (1 mm voxels: millimetres, as in
  // the reference). docs/algorithms/optimizer.md, "Units".
  double logSpacing = 0;
  for (int dom = 0; dom < system_->numDomains(); ++dom) logSpacing += std::log(system_->domain(dom).spacing());
  shapeSpaceUnit_ = std::exp(logSpacing / system_->numDomains());
  bool sameSpacing = true;  // then the unit is that spacing exactly (exp(log h) may round)
  for (int dom = 1; dom < system_->numDomains(); ++dom)
    sameSpacing = sameSpacing && system_->domain(dom).spacing() == system_->domain(0).spacing();
  if (sameSpacing) shapeSpaceUnit_ = system_->domain(0).spacing();
  typename FeatureShapeMatrix<D>::FeatureList features{std::make_shared<PositionFeature<D>>(1.0 / shapeSpaceUnit_)};
  optimizer_ = std::make_unique<Optimizer<D>>(*system_, oo, features);
}

template <unsigned D>
void Run<D>::placeAlignedFirstParticles() {
  const int N = system_->numShapes(), dps = system_->domainsPerShape();
  constexpr std::size_t kSamples = 3000;
  std::vector<std::vector<PointD<D>>> samples(std::size_t(system_->numDomains()));
#pragma omp parallel for schedule(dynamic, 1)
  for (int dom = 0; dom < system_->numDomains(); ++dom)
    samples[std::size_t(dom)] = system_->domain(dom).surfaceSamples(kSamples);
  std::vector<PositionsD<D>> perShape(static_cast<std::size_t>(N));
  for (int sh = 0; sh < N; ++sh) {
    std::size_t rows = 0;
    for (int d = 0; d < dps; ++d) rows += samples[std::size_t(system_->domainIndex(sh, d))].size();
    PositionsD<D>& P = perShape[std::size_t(sh)];
    P.resize(Eigen::Index(rows), int(D));
    Eigen::Index r = 0;
    for (int d = 0; d < dps; ++d)
      for (const auto& q : samples[std::size_t(system_->domainIndex(sh, d))])
        P.row(r++) = applyTransform<D>(system_->prefixTransform(sh), q).transpose();
    if (P.rows() < Eigen::Index(D + 1))
      throw InvalidArgument(s_.inputs[std::size_t(system_->domainIndex(sh, 0))] +
                            ": too few valid surface points to align the shape");
  }
  const SurfaceAlignmentResult<D> al = alignSurfaces<D>(perShape, s_.procrustesScaling);
  double worst = 0;
  for (int sh = 0; sh < N; ++sh) {
    system_->setProcrustesTransform(sh, al.toReference[std::size_t(sh)]);
    worst = std::max(worst, al.rms[std::size_t(sh)]);
    {
      const MatrixD<D> A = al.toReference[std::size_t(sh)].template topLeftCorner<int(D), int(D)>();
      const double sc = std::pow(std::abs(A.determinant()), 1.0 / double(D));
      log::debug(inputStem(s_.inputs[std::size_t(system_->domainIndex(sh, 0))]) + ": aligned by " +
                  formatDouble(detail::rotationDegrees<D>(A)) + " degrees, scale " + formatDouble(sc) +
                  ", RMS " + formatDouble(al.rms[std::size_t(sh)]));
    }
    if (!al.converged[std::size_t(sh)])
      log::warning(s_.inputs[std::size_t(system_->domainIndex(sh, 0))] + ": initial surface alignment did not converge in " +
                   std::to_string(al.iterations[std::size_t(sh)]) + " iterations");
  }
  log::info("initial alignment: largest RMS surface distance to the first shape " + formatDouble(worst));
  // First particle: shape 0's usual one; on every other shape the surface point nearest to its
  // image under the alignment.
  std::vector<PositionsD<D>> first(std::size_t(system_->numDomains()), PositionsD<D>(1, int(D)));
  for (int d = 0; d < dps; ++d) {
    const int dom0 = system_->domainIndex(0, d);
    const PointD<D> p0 = system_->domain(dom0).firstParticle();
    const PointD<D> w0 = applyTransform<D>(system_->localToWorld(0), p0);
    first[std::size_t(dom0)].row(0) = p0.transpose();
    for (int sh = 1; sh < N; ++sh) {
      const int dom = system_->domainIndex(sh, d);
      const TransformD<D> toLocal = system_->localToWorld(sh).inverse();
      const PointD<D> target = applyTransform<D>(toLocal, w0);
      const auto& cand = samples[std::size_t(dom)];
      if (cand.empty()) throw InvalidArgument(s_.inputs[std::size_t(dom)] + ": no valid surface point for the first particle");
      const detail::SampleIndex<D> index(cand);
      first[std::size_t(dom)].row(0) = index.points.row(index.nearest(target));
    }
  }
  system_->setAllLocalPositions(first);
}

template <unsigned D>
PhaseSettings Run<D>::phaseBase(const std::string& name, int iterations, double weight, bool entropy, double crit,
                                double rho) const {
  PhaseSettings p;
  p.name = name;
  p.iterations = iterations;
  p.weight = weight;
  if (entropy) p.correspondence = std::make_shared<EnsembleEntropyTerm>();
  else p.correspondence = std::make_shared<MeanEnergyTerm>();
  p.startRegularization = s_.startingRegularization;
  p.endRegularization = s_.endingRegularization;
  p.regularizationInterval = s_.recomputeRegularizationInterval;
  p.criterion = crit;
  p.procrustesInterval = s_.procrustesInterval;
  p.procrustes.scaling = s_.procrustesScaling;
  p.procrustes.rotation = s_.procrustesRotationTranslation;
  p.procrustes.translation = s_.procrustesRotationTranslation;
  p.procrustes.minimumPoints = 10;
  p.curvatureStrength = s_.adaptivityMode == 1 ? 0.0 : rho;
  // drift removal under the mean energy only (initialization): under the ensemble entropy it also
  // blocks the collective sliding a moving feature needs (box-bump 2D: first mode 61% with, 93% without)
  p.driftFree = !entropy;
  return p;
}

template <unsigned D>
void Run<D>::plan() {
  const int mode = s_.processingMode, dps = s_.domainsPerShape;
  std::vector<int> counts(static_cast<std::size_t>(dps));
  for (int d = 0; d < dps; ++d) counts[std::size_t(d)] = system_->numParticles(d);
  const bool init = opt_.initializeOnly || mode >= 0;
  int round = 0;
  while (init) {
    std::vector<int> split(std::size_t(dps), 0);
    bool any = false;
    for (int d = 0; d < dps; ++d) {
      split[std::size_t(d)] = std::min(counts[std::size_t(d)], s_.numberOfParticles[std::size_t(d)] - counts[std::size_t(d)]);
      counts[std::size_t(d)] += split[std::size_t(d)];
      any = any || split[std::size_t(d)] > 0;
    }
    if (!any) break;
    ++round;
    PlannedPhase ph;
    ph.settings = phaseBase("init" + std::to_string(round), s_.iterationsPerSplit, s_.initialRelativeWeighting,
                            s_.useShapeStatisticsInInit, s_.initCriterion, 0.0);
    ph.settings.startRegularization = s_.startingRegularization;
    ph.split = split;
    ph.splitRound = round;
    phases_.push_back(ph);
  }
  for (int d = 0; d < dps; ++d)
    if (counts[std::size_t(d)] != s_.numberOfParticles[std::size_t(d)])
      throw InvalidArgument("processing_mode " + std::to_string(mode) + " skips initialization, but the point files hold " +
                            std::to_string(counts[std::size_t(d)]) + " particles per domain, not " +
                            std::to_string(s_.numberOfParticles[std::size_t(d)]));
  if (opt_.initializeOnly) return;
  if ((mode >= 1 || mode == -1) && s_.adaptivityStrength > 0) {
    PlannedPhase ph;
    ph.settings = phaseBase("adapt", s_.iterationsPerSplit, s_.initialRelativeWeighting, s_.useShapeStatisticsInInit,
                            s_.initCriterion, s_.adaptivityStrength);
    phases_.push_back(ph);
  }
  if (mode >= 2 || mode == -2) {
    const int T = s_.optimizationIterations - s_.optimizationIterationsCompleted;
    if (T > 0) {
      PlannedPhase ph;
      ph.settings = phaseBase("optimize", T, s_.relativeWeighting, s_.startingRegularization != s_.endingRegularization,
                              s_.optCriterion, s_.adaptivityStrength);
      phases_.push_back(ph);
    }
  }
}

template <unsigned D>
CheckpointData Run<D>::snapshot(int phaseIndex) const {
  CheckpointData c;
  c.parametersXml = params_.toXml();
  c.dimension = int(D);
  c.phaseIndex = phaseIndex;
  c.totalIterations = totalIterations_;
  for (int d = 0; d < system_->domainsPerShape(); ++d) c.counts.push_back(system_->numParticles(d));
  for (int dom = 0; dom < system_->numDomains(); ++dom) c.positions.push_back(system_->localPositions(dom));
  const auto& st = optimizer_->state();
  c.sigma = st.sigma;
  c.timeStep = st.timeStep;
  c.maxTime = st.maxTime;
  c.minTime = st.minTime;
  c.curvatureLow = st.curvatureLow;
  c.curvatureHigh = st.curvatureHigh;
  c.previousEnergy = st.previousEnergy;
  c.havePreviousEnergy = st.havePreviousEnergy;
  c.saturation = st.saturation;
  c.iteration = st.iteration;
  for (int sh = 0; sh < system_->numShapes(); ++sh) c.procrustes.push_back(system_->procrustesTransform(sh));
  c.logRows = logRows_;
  c.phaseSeconds = phaseSeconds_;
  c.phaseCoverage = phaseCoverage_;
  c.phaseCoverageMean = phaseCoverageMean_;
  return c;
}

template <unsigned D>
void Run<D>::restore(const CheckpointData& c) {
  const std::string where = checkpointPath() + ": ";
  if (c.dimension != int(D) || int(c.positions.size()) != system_->numDomains() ||
      int(c.counts.size()) != system_->domainsPerShape() || int(c.procrustes.size()) != system_->numShapes())
    throw InvalidArgument(where + "the checkpoint does not match the inputs of this parameter file");
  if (c.parametersXml != params_.toXml())
    log::warning(where + "the parameters differ from those of the run that wrote the checkpoint");
  std::vector<PositionsD<D>> pos;
  for (const auto& m : c.positions) pos.push_back(m);
  system_->setAllLocalPositions(pos);
  for (int dom = 0; dom < system_->numDomains(); ++dom)  // bit-exact, without re-projection
    for (int i = 0; i < int(c.positions[std::size_t(dom)].rows()); ++i)
      system_->setLocalPosition(dom, i, c.positions[std::size_t(dom)].row(i).transpose());
  for (int sh = 0; sh < system_->numShapes(); ++sh) system_->setProcrustesTransform(sh, c.procrustes[std::size_t(sh)]);
  auto& st = optimizer_->state();
  st.sigma = c.sigma;
  st.timeStep = c.timeStep;
  st.maxTime = c.maxTime;
  st.minTime = c.minTime;
  st.curvatureLow = c.curvatureLow;
  st.curvatureHigh = c.curvatureHigh;
  st.previousEnergy = c.previousEnergy;
  st.havePreviousEnergy = c.havePreviousEnergy != 0;
  st.saturation = c.saturation;
  st.iteration = c.iteration;
  logRows_ = c.logRows;
  phaseSeconds_ = c.phaseSeconds;
  phaseCoverage_ = c.phaseCoverage;
  phaseCoverageMean_ = c.phaseCoverageMean;
  totalIterations_ = c.totalIterations;
}

template <unsigned D>
RunSummary Run<D>::execute() {
  fs::create_directories(s_.outputDir);
  setup();
  plan();
  int startPhase = 0;
  bool resumed = false;
  if (opt_.resume) {
    const CheckpointData c = readCheckpoint(checkpointPath());
    if (c.phaseIndex < 0 || c.phaseIndex > int(phases_.size()))
      throw InvalidArgument(checkpointPath() + ": phase " + std::to_string(c.phaseIndex) + " is not in this run's schedule");
    restore(c);
    startPhase = c.phaseIndex;
    resumed = true;
  }
  phaseSeconds_.resize(phases_.size(), 0.0);
  phaseCoverage_.resize(phases_.size(), 0.0);
  phaseCoverageMean_.resize(phases_.size(), 0.0);
  RunSummary sum;
  sum.dimension = int(D);
  sum.shapes = system_->numShapes();
  sum.domainsPerShape = system_->domainsPerShape();
  long planned = 0;
  for (const auto& ph : phases_) planned += ph.settings.iterations;
  Progress progress(opt_.initializeOnly ? "initialize" : "optimize", std::size_t(std::max(planned, 1L)),
                    opt_.showProgress ? Progress::Style::Auto : Progress::Style::Silent);
  long doneIterations = 0;
  for (int pi = 0; pi < startPhase; ++pi) doneIterations += phases_[std::size_t(pi)].settings.iterations;
  IterationRecord last;
  bool interrupted = false;
  for (int pi = startPhase; pi < int(phases_.size()) && !interrupted; ++pi) {
    PlannedPhase& ph = phases_[std::size_t(pi)];
    if (!(resumed && pi == startPhase)) {
      for (int d = 0; d < system_->domainsPerShape(); ++d) {
        const int count = std::size_t(d) < ph.split.size() ? ph.split[std::size_t(d)] : 0;
        if (count <= 0) continue;
        const int n = system_->numParticles(d);
        const SplitReport rep = s_.splitPlacement == 1 ? coverageSplit<D>(*system_, d, count, surfaceSamples())
                                                       : consensusSplit<D>(*system_, d, count, s_.randomSeed);
        if (rep.fallbacks > 0) log::info("split " + std::to_string(ph.splitRound) + ": " + std::to_string(rep.fallbacks) +
                                         " new particles needed a fallback placement");
        auto& st = optimizer_->state();
        for (int sh = 0; sh < system_->numShapes(); ++sh) {  // children inherit their parent's sigma
          auto& sg = st.sigma[std::size_t(system_->domainIndex(sh, d))];
          sg.resize(std::size_t(n + count), 0.0);
          for (int j = 0; j < count; ++j) sg[std::size_t(n + j)] = sg[std::size_t(j)];
        }
      }
      optimizer_->startPhase(ph.settings);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double secondsBefore = phaseSeconds_[std::size_t(pi)];
    optimizer_->run(ph.settings, [&](const IterationRecord& rec) {
      logRows_.push_back(detail::energyLogRow(rec));
      last = rec;
      ++totalIterations_;
      ++doneIterations;
      progress.update(std::size_t(doneIterations), rec.phase + " it " + std::to_string(rec.iteration + 1) + " E " +
                                                       formatDouble(rec.totalEnergy));
      phaseSeconds_[std::size_t(pi)] =
          secondsBefore + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (opt_.stopAfterIterations >= 0 && totalIterations_ >= opt_.stopAfterIterations) {
        interrupted = true;
        saveCheckpoint(pi);
        return false;
      }
      if (s_.checkpointingInterval > 0 && totalIterations_ % s_.checkpointingInterval == 0) {
        saveCheckpoint(pi);
        detail::writeEnergyLog((fs::path(s_.outputDir) / "energy.csv").string(), logRows_);
      }
      return true;
    });
    if (interrupted) break;
    {
      const CoverageReport cov = measureCoverage<D>(*system_, surfaceSamples());
      phaseCoverage_[std::size_t(pi)] = cov.worst;
      phaseCoverageMean_[std::size_t(pi)] = cov.mean;
      sum.finalCoverage = cov.worst;
      sum.finalCoverageDomain = cov.worstDomain;
      if (!logRows_.empty()) logRows_.back() += formatDouble17(cov.worst);
      log::info(ph.settings.name + ": coverage " + formatDouble(cov.worst) + " mean spacings (worst: " +
                inputStem(s_.inputs[std::size_t(std::max(cov.worstDomain, 0))]) + "), mean " + formatDouble(cov.mean));
    }
    if (ph.splitRound > 0 && s_.saveInitSplits) {
      int n = system_->numParticles(0);
      detail::writeParticleFiles<D>(*system_, s_.inputs,
                                    (fs::path(s_.outputDir) / ("split" + std::to_string(ph.splitRound) + "_" +
                                                               std::to_string(n) + "pts")).string(),
                                    "");
    }
  }
  for (std::size_t pi = 0; pi < phases_.size(); ++pi)
    sum.phases.push_back({phases_[pi].settings.name, phases_[pi].settings.iterations, phaseSeconds_[pi],
                          phaseCoverage_[pi], phaseCoverageMean_[pi]});
  for (int d = 0; d < system_->domainsPerShape(); ++d) sum.particles.push_back(system_->numParticles(d));
  sum.totalIterations = totalIterations_;
  sum.finalSamplingEnergy = last.samplingEnergy;
  sum.finalCorrespondenceEnergy = last.correspondenceEnergy;
  sum.finalAlpha = last.alpha;
  sum.interrupted = interrupted;
  if (interrupted) return sum;
  progress.finish();
  detail::writeParticleFiles<D>(*system_, s_.inputs, s_.outputDir, s_.outputPointsPrefix, &sum.localFiles, &sum.worldFiles);
  detail::writeTransforms<D>(*system_, (fs::path(s_.outputDir) / s_.outputTransformFile).string());
  detail::writeEnergyLog((fs::path(s_.outputDir) / "energy.csv").string(), logRows_);
  detail::writeSummary((fs::path(s_.outputDir) / (opt_.initializeOnly ? "initialize_summary.json" : "optimize_summary.json"))
                           .string(),
                       params_, sum, threadCount());
  return sum;
}

}  // namespace

RunSummary runOptimization(const OptimizeSettings& settings, const Parameters& params, const RunOptions& options) {
  if (settings.inputs.empty()) throw InvalidArgument("no <inputs>");
  const ImageInfo info = readImageInfo(settings.inputs.front());
  if (info.dimension == 2) return Run<2>(settings, params, options).execute();
  if (info.dimension == 3) return Run<3>(settings, params, options).execute();
  throw InvalidArgument(settings.inputs.front() + ": " + std::to_string(info.dimension) +
                        "D image; distance transforms must be 2D or 3D");
}

}  // namespace pssm
