// Optimize correspondences on four ellipsoids without any input file:
//   1. each shape's signed distance is sampled into a ScalarGrid in memory;
//   2. an ImplicitSurfaceDomain per grid goes into a ParticleSystem;
//   3. ScheduleOptions (plain C++; defaults are the parameter table's) drive the public Schedule;
//   4. the particles are written with pssm/IO/ParticleFile.h.
// For the comparison with the command-line tool it also writes <work>/cli/ell<k>.nrrd (the same
// grids) and <work>/cli/params.xml (optimizeParametersXml of the same settings).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "pssm/Common/Exceptions.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

namespace fs = std::filesystem;
using namespace pssm;

namespace {

constexpr int kShapes = 4;
constexpr int kSize = 32;

// A first-order signed distance of an axis-aligned ellipsoid (negative inside).
double ellipsoid(const PointD<3>& x, const PointD<3>& r) {
  const PointD<3> q = x.cwiseQuotient(r);
  const double k = q.norm();
  const PointD<3> g = q.cwiseQuotient(r) / std::max(k, 1e-12);
  return (k - 1.0) / std::max(g.norm(), 1e-12);
}

ScalarGrid<3> grid(int shape) {
  const PointD<3> radii(9.0 + 0.75 * shape, 7.0, 5.5 + 0.4 * (shape % 2));
  const PointD<3> origin = PointD<3>::Constant(-0.5 * (kSize - 1));
  return ScalarGrid<3>::sample({kSize, kSize, kSize}, PointD<3>::Ones(), origin,
                               [&](const PointD<3>& x) { return ellipsoid(x, radii); });
}

// The grid as a NRRD file with an attached header (floats, little endian), exact spacing/origin.
void writeNrrd(const std::string& path, const ScalarGrid<3>& g) {
  std::ofstream o(path, std::ios::binary);
  char buf[256];
  o << "NRRD0004\ntype: float\ndimension: 3\n";
  o << "sizes: " << g.size[0] << " " << g.size[1] << " " << g.size[2] << "\n";
  o << "space: left-posterior-superior\n";
  std::snprintf(buf, sizeof buf, "space directions: (%.17g,0,0) (0,%.17g,0) (0,0,%.17g)\n", g.spacing[0],
                g.spacing[1], g.spacing[2]);
  o << buf;
  std::snprintf(buf, sizeof buf, "space origin: (%.17g,%.17g,%.17g)\n", g.origin[0], g.origin[1], g.origin[2]);
  o << buf << "endian: little\nencoding: raw\n\n";
  o.write(reinterpret_cast<const char*>(g.values.data()), std::streamsize(g.values.size() * sizeof(float)));
  if (!o) throw IOError(path + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: library-optimize <work-folder>\n";
    return 2;
  }
  try {
    const fs::path work = argv[1];
    fs::create_directories(work / "library");
    fs::create_directories(work / "cli");

    // 1-2: in-memory domains
    ParticleSystem<3> system(kShapes, 1);
    std::vector<ScalarGrid<3>> grids;
    for (int s = 0; s < kShapes; ++s) {
      grids.push_back(grid(s));
      system.setDomain(s, std::make_shared<ImplicitSurfaceDomain<3>>(grids.back(), ImplicitDomainOptions{},
                                                                     "ellipsoid " + std::to_string(s)));
    }
    // 3: the schedule from plain options
    OptimizeSettings settings;  // the file-level settings only to write the comparison file
    ScheduleOptions& o = settings.schedule;
    o.numberOfParticles = {48};
    o.iterationsPerSplit = 40;
    o.optimizationIterations = 80;
    o.relativeWeighting = 10;
    o.procrustesInterval = 5;
    Schedule<3> schedule(system, o);
    long iterations = 0;
    Schedule<3>::Callbacks cb;
    cb.iteration = [&](int, const IterationRecord&) { return ++iterations, true; };
    cb.phaseEnd = [&](int, const PhaseReport& r) {
      std::cout << r.name << ": coverage " << r.coverage << "\n";
    };
    const ScheduleResult result = schedule.run(cb);
    // 4: particles, named as pssm-optimize names them
    for (int s = 0; s < kShapes; ++s) {
      const std::string stem = (work / "library" / ("ell" + std::to_string(s))).string();
      writeParticles(stem + "_local.particles", system.localPositions(s));
      writeParticles(stem + "_world.particles", system.worldPositions(s));
    }
    // the same inputs and settings for the command-line tool
    for (int s = 0; s < kShapes; ++s) {
      const std::string path = (work / "cli" / ("ell" + std::to_string(s) + ".nrrd")).string();
      writeNrrd(path, grids[std::size_t(s)]);
      settings.inputs.push_back(path);
    }
    settings.outputDir = (work / "cli" / "out").string();
    settings.saveInitSplits = false;
    settings.checkpointingInterval = 0;
    std::ofstream((work / "cli" / "params.xml").string()) << optimizeParametersXml(settings);
    std::cout << "library-optimize: " << kShapes << " shapes, " << system.numParticles(0) << " particles, "
              << iterations << " iterations, final coverage " << result.phases.back().coverage << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "library-optimize: error: " << e.what() << "\n";
    return 2;
  }
}
