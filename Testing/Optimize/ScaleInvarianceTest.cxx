// Issue 9: the same cohort with its images scaled (spacing and size) must give the same particles
// up to the scale. With exact binary scalings (x 0.25, x 4) every length in the optimizer scales
// exactly, so the particles must agree to rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "OptimizeTestSupport.h"
#include "pssm/IO/ParticleFile.h"

namespace fs = std::filesystem;
using namespace pssm;
using namespace pssm::test;

namespace {
/// Ellipse with radii (a, b) and a round bump of radius c centred on the boundary at angle phi:
/// f = min(ellipse, bump), homogeneous of degree 1 in (x, a, b, c).
double bumpyEllipse(const PointD<2>& x, double a, double b, double c, double phi) {
  const double e = (std::sqrt((x[0] / a) * (x[0] / a) + (x[1] / b) * (x[1] / b)) - 1.0) * std::min(a, b);
  const PointD<2> centre(a * std::cos(phi), b * std::sin(phi));
  return std::min(e, (x - centre).norm() - c);
}

std::vector<PositionsD<2>> runCohort(const std::string& dir, double k) {
  fs::create_directories(dir);
  std::string inputs;
  for (int s = 0; s < 6; ++s) {
    const double a = k * (14.0 + 1.5 * s), b = k * (9.0 + 0.7 * (s % 3)), c = k * (3.0 + 0.4 * s), phi = 0.6 + 0.15 * s;
    const std::string path = dir + "/shape_" + std::to_string(s) + ".nrrd";
    writeAnalyticDT<2>(path, 64, k, [&](const PointD<2>& x) { return bumpyEllipse(x, a, b, c, phi); });
    inputs += path + "\n";
  }
  std::ofstream(dir + "/params.xml") << "<?xml version=\"1.0\" ?>\n<inputs>\n" << inputs
                                     << "</inputs>\n<output_dir>" << dir << "/out</output_dir>\n"
                                     << "<number_of_particles>32</number_of_particles>\n"
                                     << "<iterations_per_split>80</iterations_per_split>\n"
                                     << "<optimization_iterations>150</optimization_iterations>\n"
                                     << "<relative_weighting>10</relative_weighting>\n"
                                     << "<initial_relative_weighting>0.05</initial_relative_weighting>\n"
                                     << "<procrustes_interval>10</procrustes_interval>\n"
                                     << "<checkpointing_interval>0</checkpointing_interval>\n"
                                     << "<save_init_splits>0</save_init_splits>\n";
  const RunSummary sum = runParameterFile(dir + "/params.xml");
  std::vector<PositionsD<2>> out;
  for (const auto& f : sum.localFiles) out.push_back(readParticles(f, 2));
  return out;
}
}  // namespace

TEST(ScaleInvariance, ScaledCohortGivesScaledParticles) {
  const std::string root = freshDirectory("scale-invariance");
  const auto base = runCohort(root + "/x1", 1.0);
  for (double k : {0.25, 4.0}) {
    const auto scaled = runCohort(root + "/x" + std::to_string(k), k);
    ASSERT_EQ(scaled.size(), base.size());
    double worst = 0, spacing = 0;
    for (std::size_t s = 0; s < base.size(); ++s) {
      ASSERT_EQ(scaled[s].rows(), base[s].rows());
      worst = std::max(worst, (scaled[s] / k - base[s]).cwiseAbs().maxCoeff());
      const auto nn = nearestNeighbourDistances(base[s]);
      for (double d : nn) spacing += d / double(nn.size() * base.size());
    }
    std::cout << "[measure] scale " << k << ": largest particle difference " << worst / spacing
              << " mean spacings\n";
    EXPECT_LT(worst, 1e-6 * spacing) << "scale " << k;
  }
}
