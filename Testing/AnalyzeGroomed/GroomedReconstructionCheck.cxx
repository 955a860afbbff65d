// pssm-check-groomed-reconstruction RUN_DIR [VOXEL]
// The issue-5 known-answer check on real pipeline output (Examples/default/run.sh): every subject is
// reconstructed from its own particles by warping the template (the groomed mesh of the subject
// closest to the mean, as the report does) through a thin-plate spline, and each warped vertex's
// distance to that subject's groomed surface (marching cubes of its distance transform) is measured
// in voxels. Prints mean and max per subject; exits 1 when any vertex is 0.5 voxel or farther.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "pssm/Analyze/ReconstructionWarp.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Mesh/SurfacePoint.h"

namespace fs = std::filesystem;
using namespace pssm;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s RUN_DIR [VOXEL_SIZE]\n", argv[0]);
    return 2;
  }
  const fs::path run = argv[1];
  const double voxel = argc > 2 ? std::stod(argv[2]) : 1.0;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(run / "groomed"))
    if (e.path().extension() == ".vtk") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  if (names.size() < 3) {
    std::fprintf(stderr, "%s: fewer than 3 groomed meshes\n", run.c_str());
    return 2;
  }
  std::vector<TriangleMesh> meshes;
  std::vector<PointMatrix> local, world;
  for (const auto& n : names) {
    meshes.push_back(readMesh((run / "groomed" / (n + ".vtk")).string()));
    local.push_back(readParticles((run / "particles" / (n + "_local.particles")).string()));
    world.push_back(readParticles((run / "particles" / (n + "_world.particles")).string()));
  }
  // template: the subject whose world particles are closest to the mean shape
  PointMatrix mean = PointMatrix::Zero(world[0].rows(), 3);
  for (const auto& w : world) mean += w;
  mean /= double(world.size());
  std::size_t t = 0;
  double best = 1e300;
  for (std::size_t s = 0; s < world.size(); ++s) {
    double d = (world[s] - mean).squaredNorm();
    if (d < best) best = d, t = s;
  }
  const double lambda = 0.01 * medianNearestNeighbourDistance(local[t]);
  ThinPlateSpline3 tps(local[t], lambda);
  PointMatrix templV = meshes[t].V;
  double worst = 0;
  std::printf("template %s, %zu particles, lambda %.4g\nsubject,mean_voxels,max_voxels\n", names[t].c_str(),
              std::size_t(local[t].rows()), lambda);
  for (std::size_t s = 0; s < names.size(); ++s) {
    PointMatrix warped = tps.warp(local[s], templV);
    double sum = 0, mx = 0;
    for (Eigen::Index v = 0; v < warped.rows(); ++v) {
      double d = 0;
      closestSurfacePoint(meshes[s], warped.row(v).transpose(), &d);
      d /= voxel;
      sum += d;
      mx = std::max(mx, d);
    }
    worst = std::max(worst, mx);
    std::printf("%s,%.4f,%.4f\n", names[s].c_str(), sum / double(warped.rows()), mx);
  }
  std::printf("worst vertex over all subjects: %.4f voxel (bound 0.5)\n", worst);
  return worst < 0.5 ? 0 : 1;
}
