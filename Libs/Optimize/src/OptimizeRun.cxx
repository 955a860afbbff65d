#include "pssm/Optimize/OptimizeRun.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "RunOutputs.h"
#include "TimeModelOutputs.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/FileNames.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Progress.h"
#include "pssm/Common/Threads.h"
#include "pssm/IO/ImageIO.h"
#include "pssm/IO/ParticleFile.h"
#include "GeodesicSetup.h"
#include "RunSetup.h"
#include "pssm/Optimize/Checkpoint.h"
#include "pssm/Optimize/DomainRegistry.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Particles/GeodesicSurfaceDomain.h"

namespace fs = std::filesystem;

namespace pssm {

namespace {

template <unsigned D>
class Run {
public:
  Run(const OptimizeSettings& s, const Parameters& p, const RunOptions& o) : s_(s), params_(p), opt_(o) {}
  RunSummary execute();

private:
  void setup();
  CheckpointData snapshot() const;
  void restore(const CheckpointData& c);
  std::string checkpointPath() const { return (fs::path(s_.outputDir) / "checkpoint.bin").string(); }
  void saveCheckpoint() const {
    const CheckpointData c = snapshot();
    writeCheckpoint(checkpointPath(), c);
    if (s_.keepCheckpoints)
      writeCheckpoint((fs::path(s_.outputDir) / ("checkpoint_" + std::to_string(schedule_->progress().totalIterations) +
                                                 ".bin")).string(),
                      c);
  }

  const OptimizeSettings& s_;
  const Parameters& params_;
  RunOptions opt_;
  std::unique_ptr<ParticleSystem<D>> system_;
  std::unique_ptr<Schedule<D>> schedule_;
  std::vector<std::string> logRows_;
  std::vector<detail::SurfaceFeatureDomainInfo> featureInfo_;
};

/// The file layer's setup: domains from the inputs (DomainRegistry), constraints, transforms,
/// initial particles from point files; then the schedule (which places the first particles when
/// there are none) and the fixed landmarks.
template <unsigned D>
void Run<D>::setup() {
  system_ = detail::buildParticleSystem<D>(s_);
  schedule_ = std::make_unique<Schedule<D>>(*system_, detail::scheduleOptionsOf(s_), opt_.initializeOnly,
                                            detail::correspondenceFeatures<D>(s_, *system_, &featureInfo_));
  schedule_->setDomainNames(detail::domainNames(s_));
  detail::markFixedLandmarks(*system_, s_);
}

template <unsigned D>
CheckpointData Run<D>::snapshot() const {
  CheckpointData c;
  const ScheduleProgress& pr = schedule_->progress();
  c.parametersXml = params_.toXml();
  c.dimension = int(D);
  c.phaseIndex = pr.phaseIndex;
  c.totalIterations = pr.totalIterations;
  for (int d = 0; d < system_->domainsPerShape(); ++d) c.counts.push_back(system_->numParticles(d));
  for (int dom = 0; dom < system_->numDomains(); ++dom) c.positions.push_back(system_->localPositions(dom));
  const auto& st = schedule_->optimizer().state();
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
  c.phaseSeconds = pr.phaseSeconds;
  c.phaseCoverage = pr.phaseCoverage;
  c.phaseCoverageMean = pr.phaseCoverageMean;
  for (int dom = 0; dom < system_->numDomains(); ++dom) {
    if (system_->isDomainFixed(dom)) c.fixedDomains.push_back(dom);
    std::vector<int> f;
    const int n = system_->numParticles(system_->typeOf(dom));
    for (int i = 0; i < n; ++i)
      if (!system_->isDomainFixed(dom) && system_->isParticleFixed(dom, i)) f.push_back(i);
    c.fixedParticles.push_back(f);
  }
  c.procrustesNotConverged = pr.procrustesNotConverged;
  c.procrustesNotConvergedPhase = pr.procrustesNotConvergedPhase;
  c.shapeModelState = schedule_->shapeModelState();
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
  system_->setAllLocalPositions(pos, /*project=*/false);  // bit-exact, without re-projection
  for (int sh = 0; sh < system_->numShapes(); ++sh) system_->setProcrustesTransform(sh, c.procrustes[std::size_t(sh)]);
  if (!c.fixedParticles.empty()) {  // checkpoints written before fixed flags were stored keep the setup's
    if (int(c.fixedParticles.size()) != system_->numDomains())
      throw InvalidArgument(where + "the checkpoint does not match the inputs of this parameter file");
    for (int dom = 0; dom < system_->numDomains(); ++dom) {
      const int n = system_->numParticles(system_->typeOf(dom));
      for (int i = 0; i < n; ++i) system_->setParticleFixed(dom, i, false);
      for (int i : c.fixedParticles[std::size_t(dom)]) {
        if (i < 0 || i >= n) throw InvalidArgument(where + "fixed particle " + std::to_string(i) + " out of range");
        system_->setParticleFixed(dom, i, true);
      }
      system_->setDomainFixed(dom, false);
    }
    for (int dom : c.fixedDomains) system_->setDomainFixed(dom, true);
  }
  OptimizerState st;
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
  ScheduleProgress pr;
  pr.phaseIndex = c.phaseIndex;
  pr.inPhase = true;  // checkpoints are written inside a phase
  pr.totalIterations = c.totalIterations;
  pr.phaseSeconds = c.phaseSeconds;
  pr.phaseCoverage = c.phaseCoverage;
  pr.phaseCoverageMean = c.phaseCoverageMean;
  pr.procrustesNotConverged = c.procrustesNotConverged;
  pr.procrustesNotConvergedPhase = c.procrustesNotConvergedPhase;
  schedule_->restore(pr, st);
  schedule_->setShapeModelState(c.shapeModelState);
  logRows_ = c.logRows;
}

// The files a run writes whose names are known before it starts, checked against every input
// (and the parameter file) before any work: none may overwrite an input or be a non-regular file.
void checkOutputs(const OptimizeSettings& s, const Parameters& params, bool initializeOnly) {
  const fs::path dir(s.outputDir);
  std::vector<FileRole> outputs;
  for (const auto& in : s.inputs) {
    const std::string stem = (dir / subjectStem(in)).string();
    outputs.push_back({stem + "_local.particles", "local particles"});
    outputs.push_back({stem + "_world.particles", "world particles"});
  }
  outputs.push_back({(dir / s.outputTransformFile).string(), "tag <output_transform_file>"});
  outputs.push_back({(dir / "energy.csv").string(), "energy log"});
  outputs.push_back({(dir / "checkpoint.bin").string(), "checkpoint"});
  outputs.push_back({(dir / (initializeOnly ? "initialize_summary.json" : "optimize_summary.json")).string(), "summary"});
  if (!s.outputPointsPrefix.empty()) {
    const fs::path prefix = fs::path(s.outputPointsPrefix).is_absolute() ? fs::path(s.outputPointsPrefix)
                                                                         : dir / s.outputPointsPrefix;
    for (std::size_t d = 0; d < s.inputs.size(); ++d)
      for (const char* ext : {".lpts", ".wpts"})
        outputs.push_back({prefix.string() + "." + std::to_string(d) + ext, "tag <output_points_prefix>"});
  }
  std::vector<FileRole> inputs = params.inputFiles();
  for (const auto& in : s.inputs) inputs.push_back({in, "input"});
  for (const auto& in : s.pointFiles) inputs.push_back({in, "point file"});
  if (!s.parameterFile.empty()) inputs.push_back({s.parameterFile, "parameter file"});
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InvalidArgument("output directory '" + s.outputDir + "' exists and is not a directory");
  ensureOutputsSafe(outputs, inputs);
}

template <unsigned D>
RunSummary Run<D>::execute() {
  checkOutputs(s_, params_, opt_.initializeOnly);
  setup();  // every input (domains, landmark files) is checked before the output folder is made
  fs::create_directories(s_.outputDir);
  if (opt_.resume) {
    const CheckpointData c = readCheckpoint(checkpointPath());
    if (c.phaseIndex < 0 || c.phaseIndex > int(schedule_->phases().size()))
      throw InvalidArgument(checkpointPath() + ": phase " + std::to_string(c.phaseIndex) + " is not in this run's schedule");
    restore(c);
  }
  const auto& phases = schedule_->phases();
  RunSummary sum;
  sum.dimension = int(D);
  sum.shapes = system_->numShapes();
  sum.domainsPerShape = system_->domainsPerShape();
  Progress progress(opt_.initializeOnly ? "initialize" : "optimize",
                    std::size_t(std::max(schedule_->plannedIterations(), 1L)),
                    opt_.showProgress ? Progress::Style::Auto : Progress::Style::Silent);
  long doneIterations = 0;
  for (int pi = 0; pi < schedule_->progress().phaseIndex; ++pi) doneIterations += phases[std::size_t(pi)].settings.iterations;
  Schedule<D>& schedule = *schedule_;
  typename Schedule<D>::Callbacks cb;
  cb.iteration = [&](int, const IterationRecord& rec) {
    logRows_.push_back(detail::energyLogRow(rec));
    ++doneIterations;
    progress.update(std::size_t(doneIterations),
                    rec.phase + " it " + std::to_string(rec.iteration + 1) + " E " + formatDouble(rec.totalEnergy));
    const long total = schedule.progress().totalIterations;
    if (opt_.stopAfterIterations >= 0 && total >= opt_.stopAfterIterations) {
      saveCheckpoint();
      return false;
    }
    if (s_.checkpointingInterval > 0 && total % s_.checkpointingInterval == 0) {
      saveCheckpoint();
      detail::writeEnergyLog((fs::path(s_.outputDir) / "energy.csv").string(), logRows_);
    }
    return true;
  };
  cb.phaseEnd = [&](int pi, const PhaseReport& rep) {
    sum.finalCoverage = rep.coverage;
    sum.finalCoverageDomain = rep.coverageDomain;
    if (!logRows_.empty()) logRows_.back() += formatDouble17(rep.coverage);
    const PlannedPhase& ph = phases[std::size_t(pi)];
    if (ph.splitRound > 0 && s_.saveInitSplits)
      detail::writeParticleFiles<D>(*system_, s_.inputs,
                                    (fs::path(s_.outputDir) / ("split" + std::to_string(ph.splitRound) + "_" +
                                                               std::to_string(system_->numParticles(0)) + "pts"))
                                        .string(),
                                    "");
  };
  const ScheduleResult res = schedule.run(cb);
  for (const auto& rep : res.phases)
    sum.phases.push_back({rep.name, rep.iterations, rep.seconds, rep.coverage, rep.coverageMean});
  for (int d = 0; d < system_->domainsPerShape(); ++d) sum.particles.push_back(system_->numParticles(d));
  sum.totalIterations = schedule.progress().totalIterations;
  sum.finalSamplingEnergy = res.last.samplingEnergy;
  sum.finalCorrespondenceEnergy = res.last.correspondenceEnergy;
  sum.finalAlpha = res.last.alpha;
  sum.finalMeanSigma = res.last.meanSigma;
  sum.finalUpdates = res.last.updates;
  sum.finalIntrinsicUpdates = res.last.intrinsicUpdates;
  sum.interrupted = res.interrupted;
  sum.notConverged = res.notConverged;
  for (std::size_t dom = 0; dom < featureInfo_.size(); ++dom) {
    const detail::SurfaceFeatureDomainInfo& f = featureInfo_[dom];
    sum.surfaceFeatures.push_back({f.vertices, f.faces, f.landmarks, f.landmarkPoints, f.attributes, f.maxSnap, f.seconds});
    if (f.unconvergedFields > 0) sum.notConverged.push_back({"landmark distance field (MeshFIM)", s_.inputs[dom], f.unconvergedFields});
  }
  if (res.interrupted) return sum;
  if constexpr (D == 3) {
    for (int dom = 0; dom < system_->numDomains() && (s_.geodesics.enabled || s_.geodesics.shortcutReport); ++dom) {
      const SurfaceDomain<3>& domain = system_->domain(dom);
      const auto* g = dynamic_cast<const GeodesicSurfaceDomain*>(&domain);
      std::shared_ptr<GeodesicSurfaceDomain> built;  // geodesic_shortcut_report on a Euclidean run
      if (!g) {
        const std::shared_ptr<const SurfaceDomain<3>> view(std::shared_ptr<const SurfaceDomain<3>>(), &domain);
        built = detail::withGeodesics(view, s_.inputs[std::size_t(dom)], s_,
                                      system_->numParticles(dom % system_->domainsPerShape()));
        g = built.get();
      }
      RunSummary::GeodesicDomainSummary gs;
      const GeodesicDomainInfo& i = g->info();
      gs.vertices = i.vertices;
      gs.tableRadius = i.maxDistance;
      gs.range = i.range;
      gs.meanEdge = i.meanEdge;
      gs.buildSeconds = i.buildSeconds;
      gs.pairs = i.storedPairs;
      gs.lookupBytes = i.lookupBytes;
      std::vector<double> radii = schedule.optimizer().state().sigma[std::size_t(dom)];
      for (double& r : radii) r *= s_.schedule.optimizer.neighborhoodToSigma;
      const auto gap = g->gapInteractions(system_->localPositions(dom), radii, built == nullptr);
      gs.interactions = gap.interactions;
      gs.acrossGap = gap.acrossGap;
      gs.acrossGapUsed = gap.acrossGapUsed;
      sum.geodesics.push_back(gs);
    }
  }
  progress.finish();
  detail::writeParticleFiles<D>(*system_, s_.inputs, s_.outputDir, s_.outputPointsPrefix, &sum.localFiles, &sum.worldFiles);
  detail::writeTransforms<D>(*system_, (fs::path(s_.outputDir) / s_.outputTransformFile).string());
  detail::writeEnergyLog((fs::path(s_.outputDir) / "energy.csv").string(), logRows_);
  if (!opt_.initializeOnly && schedule.options().shapeModel != "mean" && schedule.hasShapeModelPhase()) {
    // the time model refitted on the final particles (the optimization's last fit precedes its
    // last sweep), in the term's units, written in world units
    detail::writeTimeModelOutputs(schedule.fitShapeModel(),
                                  detail::timeModelOutputInfo(*system_, s_, s_.outputDir, s_.outputPointsPrefix,
                                                              schedule.shapeSpaceUnit()));
  }
  detail::writeSummary((fs::path(s_.outputDir) / (opt_.initializeOnly ? "initialize_summary.json" : "optimize_summary.json"))
                           .string(),
                       params_, sum, threadCount());
  return sum;
}

}  // namespace

RunSummary runOptimization(const OptimizeSettings& settings, const Parameters& params, const RunOptions& options) {
  if (detail::runDimension(settings) == 2) return Run<2>(settings, params, options).execute();
  return Run<3>(settings, params, options).execute();
}

}  // namespace pssm
