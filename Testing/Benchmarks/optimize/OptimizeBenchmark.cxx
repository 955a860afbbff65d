// pssm-bench-optimize: per-iteration cost of the optimizer over shapes and particles (µs per
// shape·particle·iteration, notes §7 compares the reference's 16-18 µs of CPU), and the wall time
// of a full run with the v5.2 iteration defaults. Prints numbers; not a test.
//   pssm-bench-optimize scaling [iterations]        shapes 10..1000 x particles 128..1024
//   pssm-bench-optimize defaults <dir>              20 ellipsoids x 256, v5.2 defaults, files in <dir>
//   pssm-bench-optimize point <shapes> <particles> <iterations>
//   pssm-bench-optimize timemodels [shapes] [particles] [iterations]
//                                                   mean vs regression vs mixed-effects iteration cost
//   pssm-bench-optimize realistic [shapes] [iterations] [particles,particles,...] [iterations per split]
//                                                   80^3..128^3 ellipsoid DTs, 128..4096 particles
//                                                   (default 4 shapes, 20 iterations, 128..4096, 100)
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <tuple>

#include "ToolMain.h"
#include "pssm/Common/Threads.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/OptimizeRun.h"
#include "pssm/Optimize/Optimizer.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Optimize/ShapeModelRegistry.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

using namespace pssm;
namespace fs = std::filesystem;

namespace {
double ellipsoidDistance(const PointD<3>& x, const PointD<3>& r) {
  const PointD<3> q = x.cwiseQuotient(r);
  const double n = q.norm();
  if (n < 1e-12) return -r.minCoeff();
  return (n - 1.0) / (q.cwiseQuotient(r) / n).norm();
}

std::shared_ptr<ImplicitSurfaceDomain<3>> ellipsoidDomain(const PointD<3>& r) {
  const int size = 32;
  const auto grid = ScalarGrid<3>::sample({size, size, size}, PointD<3>::Ones(), PointD<3>::Constant(-15.5),
                                          [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
  return std::make_shared<ImplicitSurfaceDomain<3>>(grid);
}

/// One of 8 ellipsoids of the realistic table: k = 0..7 on grids of 80^3 .. 128^3 (1 mm voxels,
/// centred), radii in proportion to the grid like the anchor ellipsoids' (20, 12.5, 10 mm in 80^3)
/// with a per-shape variation, so the particle spacing at a given count is that of groomed data.
std::shared_ptr<ImplicitSurfaceDomain<3>> realisticDomain(int k) {
  const int size = 80 + 8 * ((k * 5) % 7);  // 80, 120, 104, 88, 128, 112, 96, 80
  const double scale = double(size) / 80.0;
  const PointD<3> r = scale * PointD<3>(18 + 1.0 * k, 12.5 + 0.4 * ((k * 3) % 8) - 1.4, 10 - 0.25 * ((k * 5) % 8) + 1);
  const double half = 0.5 * double(size - 1);
  const auto grid = ScalarGrid<3>::sample({size, size, size}, PointD<3>::Ones(), PointD<3>::Constant(-half),
                                          [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
  return std::make_shared<ImplicitSurfaceDomain<3>>(grid);
}

/// FNV-1a over the bytes of every domain's local positions: a particle-identity fingerprint.
std::uint64_t positionsHash(const ParticleSystem<3>& ps) {
  std::uint64_t h = 1469598103934665603ULL;
  for (int d = 0; d < ps.numDomains(); ++d) {
    const auto& P = ps.localPositions(d);
    const unsigned char* b = reinterpret_cast<const unsigned char*>(P.data());
    for (std::size_t k = 0; k < std::size_t(P.size()) * sizeof(double); ++k) h = (h ^ b[k]) * 1099511628211ULL;
  }
  return h;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The split rounds before a timed phase: consensus split, `perSplit` iterations each, no early
/// stop, no Procrustes (environment PSSM_BENCH_LIST_SKIN, PSSM_BENCH_SIGMA_RESTART: the
/// OptimizerOptions of the same names).
ScheduleOptions splitOptions(int particles, int perSplit) {
  ScheduleOptions so;
  so.numberOfParticles = {particles};
  so.iterationsPerSplit = perSplit;
  so.initCriterion = 0;
  so.splitPlacement = 0;
  so.procrustesInterval = 0;
  // the optimizer's internal speed options, for identity checks (e.g. 0 and 0: the grid on every
  // query, no kernel-width restart)
  if (const char* v = std::getenv("PSSM_BENCH_LIST_SKIN")) so.optimizer.neighborListSkin = std::atof(v);
  if (const char* v = std::getenv("PSSM_BENCH_SIGMA_RESTART")) so.optimizer.sigmaRestartNeighbors = std::atoi(v);
  return so;
}

/// The timed phase: ensemble entropy, weight 1, alpha 10 -> 0.1, Procrustes every 10, never an
/// early stop (every point runs `iterations`).
PhaseSettings timedPhase(int iterations) {
  PhaseSettings phase;
  phase.name = "optimize";
  phase.iterations = iterations;
  phase.weight = 1.0;
  phase.correspondence = std::make_shared<EnsembleEntropyTerm>();
  phase.startRegularization = 10;
  phase.endRegularization = 0.1;
  phase.procrustesInterval = 10;
  phase.procrustes.minimumPoints = 10;
  phase.criterion = 0;
  return phase;
}

/// Time `iterations` optimization iterations (ensemble entropy, Procrustes every 10) of
/// `shapes` x `particles`; 8 distinct ellipsoid domains are shared cyclically.
void scalingPoint(int shapes, int particles, int iterations) {
  std::vector<std::shared_ptr<ImplicitSurfaceDomain<3>>> domains;
  for (int k = 0; k < 8; ++k) domains.push_back(ellipsoidDomain(PointD<3>(8 + 0.5 * k, 9 - 0.3 * k, 7 + 0.2 * k)));
  ParticleSystem<3> ps(shapes, 1);
  for (int s = 0; s < shapes; ++s) ps.setDomain(s, domains[std::size_t(s % 8)]);
  // the public schedule's split rounds (3 iterations each), then the timed phase by hand
  Schedule<3> schedule(ps, splitOptions(particles, 3), /*initializeOnly=*/true,
                       {std::make_shared<PositionFeature<3>>(1.0)});
  schedule.run();
  Optimizer<3>& opt = schedule.optimizer();
  const PhaseSettings phase = timedPhase(iterations);
  opt.startPhase(phase);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  opt.run(phase);
  const double wall = secondsSince(t0), cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double units = double(shapes) * particles * iterations;
  std::printf("%7d %9d %6d %10.3f %10.3f %12.3f %12.3f\n", shapes, particles, iterations, wall, cpu,
              1e6 * wall / units, 1e6 * cpu / units);
  std::fflush(stdout);
}

/// The optimization phase's cost per iteration with each shape model from one initialized state:
/// `shapes` ellipsoids whose radii grow with t (4 visits per subject for mixed effects), the same
/// particles and transforms before every timed run. Prints ms per iteration and the ratio to the
/// mean model.
int timeModels(int shapes, int particles, int iterations) {
  ParticleSystem<3> ps(shapes, 1);
  ShapeModelInput input;
  for (int s = 0; s < shapes; ++s) {
    const double t = double(s % 4) + 0.1 * double(s / 4);
    const double a = 0.15 * double((s / 4) % 5);  // the subject's own offset
    ps.setDomain(s, ellipsoidDomain(PointD<3>(8 + a + 0.6 * t, 9 - 0.3 * t, 7 + 0.2 * a)));
    input.explanatory.push_back(t);
    input.subjects.push_back("s" + std::to_string(s / 4));
  }
  Schedule<3> schedule(ps, splitOptions(particles, 3), /*initializeOnly=*/true, {std::make_shared<PositionFeature<3>>(1.0)});
  schedule.run();
  std::vector<PositionsD<3>> start;
  for (int d = 0; d < ps.numDomains(); ++d) start.push_back(ps.localPositions(d));
  const OptimizerState state = schedule.optimizer().state();
  std::printf("threads %d, %d shapes x %d particles, %d iterations\n%-14s %10s %10s %8s\n", threadCount(), shapes,
              particles, iterations, "model", "wall_ms/it", "cpu_ms/it", "ratio");
  double meanCpu = 0;
  // (model, EM iterations of a cold fit, warm iterations per refit; 0 = every refit cold)
  const std::vector<std::tuple<std::string, int, int>> runs = {{"mean", 0, 0},          {"regression", 0, 0},
                                                               {"mixed_effects", 50, 5}, {"mixed_effects", 50, 0},
                                                               {"mixed_effects", 20, 0}, {"mixed_effects", 10, 0}};
  for (const auto& [model, emIterations, warmIterations] : runs) {
    input.mixedEffectsIterations = std::max(emIterations, 1);
    input.mixedEffectsWarmIterations = warmIterations;
    ps.setAllLocalPositions(start, /*project=*/false);
    for (int s = 0; s < shapes; ++s) ps.setProcrustesTransform(s, TransformD<3>::Identity());
    Optimizer<3>& opt = schedule.optimizer();
    opt.state() = state;
    PhaseSettings phase;
    phase.name = "optimize_" + model;
    phase.iterations = iterations;
    phase.weight = 1.0;
    phase.correspondence = std::make_shared<EnsembleEntropyTerm>(shapeModelType(model).make(input, shapes));
    phase.startRegularization = 10;
    phase.endRegularization = 0.1;
    phase.procrustesInterval = 10;
    phase.procrustes.minimumPoints = 10;
    phase.criterion = 0;
    opt.startPhase(phase);
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    opt.run(phase);
    const double wall = secondsSince(t0), cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (model == "mean") meanCpu = cpu;
    const std::string label =
        emIterations == 0 ? model
        : warmIterations > 0 ? model + " (EM " + std::to_string(emIterations) + ", warm " + std::to_string(warmIterations) + ")"
                             : model + " (EM " + std::to_string(emIterations) + " cold)";
    std::printf("%-30s %10.2f %10.2f %8.3f\n", label.c_str(), 1e3 * wall / iterations, 1e3 * cpu / iterations,
                cpu / meanCpu);
    std::fflush(stdout);
  }
  return 0;
}

/// The per-iteration table on realistic geometry: for each particle count, `shapes` shapes (domains
/// k = s % 8 of realisticDomain), the public schedule's consensus-split rounds with
/// `perSplit` iterations each, then `iterations` timed ensemble-entropy iterations (Procrustes every
/// 10, never an early stop). Prints CPU and wall µs per shape·particle·iteration of the timed phase,
/// the final total energy and a hash of the particles (identity checks across builds and threads).
int realistic(int shapes, int iterations, const std::vector<int>& sizes, int perSplit) {
  std::vector<std::shared_ptr<ImplicitSurfaceDomain<3>>> domains;
  for (int k = 0; k < std::min(shapes, 8); ++k) domains.push_back(realisticDomain(k));
  std::printf("threads %d, realistic geometry (80^3..128^3 ellipsoid DTs), %d iterations per split\n"
              "shapes particles iters  init_cpu_s   wall_s    cpu_s  wall_us/spi  cpu_us/spi  rejected/it "
              "          energy  positions\n",
              threadCount(), perSplit);
  for (int particles : sizes) {
    ParticleSystem<3> ps(shapes, 1);
    for (int s = 0; s < shapes; ++s) ps.setDomain(s, domains[std::size_t(s % 8)]);
    const std::clock_t ci = std::clock();
    Schedule<3> schedule(ps, splitOptions(particles, perSplit), /*initializeOnly=*/true,
                         {std::make_shared<PositionFeature<3>>(1.0)});
    schedule.run();
    const double initCpu = double(std::clock() - ci) / CLOCKS_PER_SEC;
    Optimizer<3>& opt = schedule.optimizer();
    const PhaseSettings phase = timedPhase(iterations);
    opt.startPhase(phase);
    double energy = 0;
    long rejected = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    opt.run(phase, [&](const IterationRecord& r) {
      energy = r.totalEnergy;
      rejected += r.rejected;
      return true;
    });
    const double wall = secondsSince(t0), cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const double units = double(shapes) * particles * iterations;
    std::printf("%6d %9d %5d %11.2f %8.3f %8.3f %12.3f %11.3f %12.1f %16.10f  %016llx\n", shapes, particles, iterations,
                initCpu, wall, cpu, 1e6 * wall / units, 1e6 * cpu / units, double(rejected) / iterations, energy,
                static_cast<unsigned long long>(positionsHash(ps)));
    std::fflush(stdout);
  }
  return 0;
}

std::vector<int> parseList(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

int scaling(int iterations) {
  std::printf("threads %d\n shapes particles iters     wall_s      cpu_s  wall_us/spi   cpu_us/spi\n", threadCount());
  for (int s : {10, 20, 40, 80, 160}) scalingPoint(s, 256, iterations);
  for (int p : {128, 512, 1024}) scalingPoint(20, p, iterations);
  for (int s : {320, 640, 1000}) scalingPoint(s, 128, iterations);
  return 0;
}

int defaults(const std::string& dir) {
  fs::create_directories(dir);
  std::string xml = "<?xml version=\"1.0\" ?>\n<number_of_particles>256</number_of_particles>\n"
                    "<checkpointing_interval>0</checkpointing_interval>\n<save_init_splits>0</save_init_splits>\n"
                    "<output_dir>out</output_dir>\n<inputs>\n";
  for (int i = 0; i < 20; ++i) {
    const PointD<3> r(7 + 0.25 * i, 9 - 0.1 * i, 6 + 0.15 * (i % 7));
    const auto grid = ScalarGrid<3>::sample({32, 32, 32}, PointD<3>::Ones(), PointD<3>::Constant(-15.5),
                                            [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
    const std::string name = "ell" + std::to_string(i) + ".mha";
    // written through the domain-independent image writer of the IO component
    std::ofstream hdr(dir + "/" + name);
    hdr << "ObjectType = Image\nNDims = 3\nDimSize = 32 32 32\nElementSpacing = 1 1 1\nOffset = -15.5 -15.5 -15.5\n"
           "ElementType = MET_FLOAT\nElementDataFile = LOCAL\n";
    hdr.write(reinterpret_cast<const char*>(grid.values.data()), std::streamsize(grid.values.size() * sizeof(float)));
    xml += name + "\n";
  }
  xml += "</inputs>\n";
  std::ofstream(dir + "/params.xml") << xml;
  const Parameters p = parseParameterFile(dir + "/params.xml", optimizeParameterTable());
  RunOptions o;
  o.showProgress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const RunSummary s = runOptimization(optimizeSettingsFrom(p), p, o);
  const double wall = secondsSince(t0), cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("20 ellipsoids x 256 particles, v5.2 defaults (1000 per split, 2000 optimization): %ld iterations, "
              "wall %.1f s, cpu %.1f s, threads %d\n", s.totalIterations, wall, cpu, threadCount());
  for (const auto& ph : s.phases) std::printf("  %-10s %6d iterations %8.2f s\n", ph.name.c_str(), ph.iterations, ph.seconds);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  pssm::tool::defaultPassiveWaitPolicy(argv);
  const std::string mode = argc > 1 ? argv[1] : "scaling";
  if (const char* t = std::getenv("PSSM_THREADS")) setThreadCount(std::atoi(t));
  try {
    if (mode == "timemodels")
      return timeModels(argc > 2 ? std::atoi(argv[2]) : 40, argc > 3 ? std::atoi(argv[3]) : 256,
                        argc > 4 ? std::atoi(argv[4]) : 50);
    if (mode == "realistic")
      return realistic(argc > 2 ? std::atoi(argv[2]) : 4, argc > 3 ? std::atoi(argv[3]) : 20,
                       parseList(argc > 4 ? argv[4] : "128,256,512,1024,2048,4096"), argc > 5 ? std::atoi(argv[5]) : 100);
    if (mode == "scaling") return scaling(argc > 2 ? std::atoi(argv[2]) : 20);
    if (mode == "defaults") return defaults(argc > 2 ? argv[2] : "/tmp/pssm-bench-optimize");
    if (mode == "point" && argc > 4) {
      scalingPoint(std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4]));
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "pssm-bench-optimize: error: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: pssm-bench-optimize scaling [iterations] | defaults [dir] | point S P I | "
               "timemodels [S] [P] [I] | realistic [shapes] [iterations] [p1,p2,...] [iterations per split]\n";
  return 2;
}
