// Generated cohorts with known modes (LABEL slow): 20 ellipsoids with three independent radii
// (3 modes, correspondence against the analytic parameterization u = x / r) and box-bump in 2D
// and 3D (one dominant mode: the bump's position; dissertation Fig. 1.3).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "OptimizeTestSupport.h"
#include "pssm/Alignment/Procrustes.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/OptimizeRun.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {
RunSummary runXml(const std::string& dir, const std::vector<std::string>& inputs, const std::string& extra) {
  std::string xml = "<?xml version=\"1.0\" ?>\n<inputs>\n";
  for (const auto& f : inputs) xml += fs::path(f).filename().string() + "\n";
  xml += "</inputs>\n<output_dir>out</output_dir>\n<save_init_splits>0</save_init_splits>\n"
         "<checkpointing_interval>0</checkpointing_interval>\n" + extra;
  std::ofstream(dir + "/params.xml") << xml;
  const Parameters p = parseParameterFile(dir + "/params.xml", optimizeParameterTable());
  RunOptions o;
  o.showProgress = false;
  return runOptimization(optimizeSettingsFrom(p), p, o);
}

double varianceFraction(const Vector& ev, int modes) { return ev.head(modes).sum() / ev.sum(); }

// smooth minimum (union) of two distances
double smoothUnion(double a, double b, double k) {
  const double m = std::min(a, b);
  return m - k * std::log(std::exp(-(a - m) / k) + std::exp(-(b - m) / k));
}

const std::string kSchedule =
    "<iterations_per_split>150</iterations_per_split>\n<optimization_iterations>400</optimization_iterations>\n"
    "<starting_regularization>10</starting_regularization>\n<ending_regularization>0.1</ending_regularization>\n"
    "<relative_weighting>10</relative_weighting>\n<procrustes_interval>10</procrustes_interval>\n";
// Box-bump 3D: a weaker correspondence weight and a longer optimization (with weight 10 the
// particles leave the bump, whose position is the one mode, and the first mode falls to ~20%).
const std::string kBoxBump3DSchedule =
    "<iterations_per_split>150</iterations_per_split>\n<optimization_iterations>1000</optimization_iterations>\n"
    "<starting_regularization>10</starting_regularization>\n<ending_regularization>0.1</ending_regularization>\n"
    "<relative_weighting>1</relative_weighting>\n<procrustes_interval>10</procrustes_interval>\n";
}  // namespace

TEST(Cohorts, TwentyEllipsoidsThreeModesAndCorrespondenceError) {
  const std::string dir = freshDirectory("ellipsoids20");
  std::mt19937_64 rng(20);
  std::vector<std::string> inputs;
  std::vector<Vector3> radii;
  for (int i = 0; i < 20; ++i) {
    Vector3 r;
    for (int k = 0; k < 3; ++k) r[k] = 7.0 + 5.0 * double(rng() % 100000) / 100000.0;  // independent in [7, 12)
    radii.push_back(r);
    inputs.push_back(dir + "/ell" + std::to_string(i) + ".nrrd");
    writeAnalyticDT<3>(inputs.back(), 32, 1.0, [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
  }
  const RunSummary s = runXml(dir, inputs, "<number_of_particles>256</number_of_particles>\n" + kSchedule);
  const Vector ev = pcaEigenvalues(s.worldFiles);
  const double f3 = varianceFraction(ev, 3);
  // correspondence error: particle i of shape s vs the point of shape s with the cohort's mean
  // parameter u_i = mean_s(x_i^s / r^s) (normalized), in local units (voxels)
  std::vector<PointMatrix> local;
  for (const auto& f : s.localFiles) local.push_back(readParticles(f));
  double sum = 0;
  long count = 0;
  for (Eigen::Index i = 0; i < local[0].rows(); ++i) {
    Vector3 u = Vector3::Zero();
    for (std::size_t k = 0; k < local.size(); ++k) u += Vector3(local[k].row(i).transpose()).cwiseQuotient(radii[k]).normalized();
    u.normalize();
    for (std::size_t k = 0; k < local.size(); ++k) {
      const Vector3 truth = radii[k].cwiseProduct(u);
      sum += (Vector3(local[k].row(i).transpose()) - truth).norm();
      ++count;
    }
  }
  const double meanRadius = [&] {
    double m = 0;
    for (const auto& r : radii) m += r.mean();
    return m / 20.0;
  }();
  std::cout << "[measure] 20 ellipsoids x 256: first 3 modes " << 100 * f3 << "% of variance (modes "
            << ev.head(4).transpose() << "); mean correspondence error " << sum / double(count)
            << " voxels (mean radius " << meanRadius << ")\n";
  EXPECT_GT(f3, 0.99);
}

TEST(Cohorts, BoxBump3DOneDominantMode) {
  const std::string dir = freshDirectory("boxbump3");
  std::vector<std::string> inputs;
  for (int i = 0; i < 10; ++i) {
    const double bx = -6.0 + 12.0 * i / 9.0;
    inputs.push_back(dir + "/bb" + std::to_string(i) + ".nrrd");
    writeAnalyticDT<3>(inputs.back(), 36, 1.0, [&](const PointD<3>& p) {
      const Vector3 b(10, 6, 4);
      const Vector3 q = p.cwiseAbs() - b;
      const double box = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - 1.5;
      const double bump = (p - Vector3(bx, 0, 5.5)).norm() - 3.0;
      return smoothUnion(box, bump, 1.0);
    });
  }
  const RunSummary s = runXml(dir, inputs, "<number_of_particles>128</number_of_particles>\n" + kBoxBump3DSchedule);
  const Vector ev = pcaEigenvalues(s.worldFiles);
  std::cout << "[measure] box-bump 3D (10 shapes x 128): first mode " << 100 * varianceFraction(ev, 1) << "% of variance\n";
  EXPECT_GT(varianceFraction(ev, 1), 0.90);
}

TEST(Cohorts, BoxBump2DOneDominantMode) {
  const std::string dir = freshDirectory("boxbump2");
  std::vector<std::string> inputs;
  for (int i = 0; i < 10; ++i) {
    const double bx = -6.0 + 12.0 * i / 9.0;
    inputs.push_back(dir + "/bb" + std::to_string(i) + ".nrrd");
    writeAnalyticDT<2>(inputs.back(), 40, 1.0, [&](const PointD<2>& p) {
      const Vector2 b(12, 5);
      const Vector2 q = p.cwiseAbs() - b;
      const double box = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - 1.5;
      const double bump = (p - Vector2(bx, 6.5)).norm() - 3.0;
      return smoothUnion(box, bump, 1.0);
    });
  }
  const RunSummary s = runXml(dir, inputs, "<number_of_particles>64</number_of_particles>\n" + kSchedule);
  const Vector ev = pcaEigenvalues(s.worldFiles, 2);
  std::cout << "[measure] box-bump 2D (10 shapes x 64): first mode " << 100 * varianceFraction(ev, 1)
            << "% of variance (eigenvalues " << ev.head(4).transpose() << ")" << std::endl;
  EXPECT_GT(varianceFraction(ev, 1), 0.90);
}
