// End-to-end runs with <fixed_landmarks> and <fixed_domains>: restarted from point files, the
// fixed particles keep their input local coordinates bit for bit while the free ones move (and
// stay on their surfaces).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstring>

#include "OptimizeTestSupport.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/Checkpoint.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/OptimizeRun.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {
constexpr int kShapes = 4;
constexpr int kParticles = 32;

Vector3 radiiOf(int shape) { return Vector3(7.0 + 0.75 * shape, 6.0, 5.0 + 0.5 * (shape % 2)); }

// A cohort directory with four ellipsoid DTs and the local particles of a short run on them
// (start/local<i>.particles), used as <point_files> by the fixed runs.
struct FixedCohort {
  std::string dir;
  std::vector<std::string> startFiles;
};

std::string parameterXml(const std::string& outputDir, const std::string& body) {
  std::string s = "<?xml version=\"1.0\" ?>\n<inputs>\n";
  for (int i = 0; i < kShapes; ++i) s += "e" + std::to_string(i) + ".nrrd\n";
  s += "</inputs>\n<output_dir>" + outputDir + "</output_dir>\n<number_of_particles>" + std::to_string(kParticles) +
       "</number_of_particles>\n<starting_regularization>10</starting_regularization>\n"
       "<ending_regularization>0.1</ending_regularization>\n<procrustes_interval>2</procrustes_interval>\n"
       "<save_init_splits>0</save_init_splits>\n";
  return s + body;
}

RunSummary optimizeWith(const std::string& dir, const std::string& xml, RunOptions o = {}) {
  const std::string path = dir + "/params_" + std::to_string(std::hash<std::string>{}(xml)) + ".xml";
  std::ofstream(path) << xml;
  const Parameters p = parseParameterFile(path, optimizeParameterTable());
  o.showProgress = false;
  return runOptimization(optimizeSettingsFrom(p), p, o);
}

FixedCohort makeCohort(const std::string& name) {
  FixedCohort c;
  c.dir = freshDirectory(name);
  for (int i = 0; i < kShapes; ++i) {
    const Vector3 r = radiiOf(i);
    writeAnalyticDT<3>(c.dir + "/e" + std::to_string(i) + ".nrrd", 24, 1.0,
                       [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
  }
  optimizeWith(c.dir, parameterXml("start", "<iterations_per_split>4</iterations_per_split>\n"
                                            "<optimization_iterations>4</optimization_iterations>\n"));
  for (int i = 0; i < kShapes; ++i) c.startFiles.push_back(c.dir + "/start/e" + std::to_string(i) + "_local.particles");
  return c;
}

// Optimize only (processing_mode -2) from the cohort's start particles, with `extra` parameters.
std::string restartXml(const std::string& out, const std::string& extra) {
  std::string body = "<processing_mode>-2</processing_mode>\n<optimization_iterations>10</optimization_iterations>\n"
                     "<point_files>\n";
  for (int i = 0; i < kShapes; ++i) body += "start/e" + std::to_string(i) + "_local.particles\n";
  return parameterXml(out, body + "</point_files>\n" + extra);
}

std::vector<PointMatrix> restartFrom(const FixedCohort& c, const std::string& out, const std::string& extra) {
  optimizeWith(c.dir, restartXml(out, extra));
  std::vector<PointMatrix> result;
  for (int i = 0; i < kShapes; ++i) result.push_back(readParticles(c.dir + "/" + out + "/e" + std::to_string(i) + "_local.particles"));
  return result;
}

bool sameBits(const PointMatrix& a, const PointMatrix& b, Eigen::Index row) {
  for (Eigen::Index d = 0; d < a.cols(); ++d)
    if (std::memcmp(&a(row, d), &b(row, d), sizeof(double)) != 0) return false;
  return true;
}
}  // namespace

TEST(FixedParticles, FixedLandmarksKeepTheirInputCoordinatesWhileOthersMove) {
  const FixedCohort c = makeCohort("fixed-landmarks");
  const std::vector<std::pair<int, int>> fixed = {{0, 3}, {0, 17}, {1, 0}, {2, 31}, {3, 8}, {3, 9}};
  std::string list = "<fixed_landmarks>";
  for (const auto& [dom, i] : fixed) list += " " + std::to_string(dom) + " " + std::to_string(i);
  const auto after = restartFrom(c, "out", list + " </fixed_landmarks>\n");
  for (int dom = 0; dom < kShapes; ++dom) {
    const PointMatrix before = readParticles(c.startFiles[std::size_t(dom)]);
    ASSERT_EQ(before.rows(), kParticles);
    ASSERT_EQ(after[std::size_t(dom)].rows(), kParticles);
    int moved = 0, free = 0;
    for (Eigen::Index i = 0; i < kParticles; ++i) {
      const bool isFixed = std::count(fixed.begin(), fixed.end(), std::make_pair(dom, int(i))) > 0;
      const bool same = sameBits(before, after[std::size_t(dom)], i);
      if (isFixed) {
        EXPECT_TRUE(same) << "fixed particle " << i << " of domain " << dom << " moved from (" << before.row(i)
                          << ") to (" << after[std::size_t(dom)].row(i) << ")";
      } else {
        ++free;
        moved += (before.row(i) - after[std::size_t(dom)].row(i)).norm() > 1e-6;
      }
      EXPECT_LT(std::abs(ellipsoidDistance(after[std::size_t(dom)].row(i).transpose(), radiiOf(dom))), 0.05)
          << "domain " << dom << " particle " << i;
    }
    EXPECT_GT(moved, free / 2) << "domain " << dom << ": only " << moved << " of " << free << " free particles moved";
  }
}

TEST(FixedParticles, FixedDomainKeepsEveryParticleWhileOtherDomainsMove) {
  const FixedCohort c = makeCohort("fixed-domains");
  const int fixedDomain = 1;
  const auto after = restartFrom(c, "out", "<fixed_domains>" + std::to_string(fixedDomain) + "</fixed_domains>\n");
  for (int dom = 0; dom < kShapes; ++dom) {
    const PointMatrix before = readParticles(c.startFiles[std::size_t(dom)]);
    ASSERT_EQ(before.rows(), kParticles);
    ASSERT_EQ(after[std::size_t(dom)].rows(), kParticles);
    int unchanged = 0, moved = 0;
    for (Eigen::Index i = 0; i < kParticles; ++i) {
      unchanged += sameBits(before, after[std::size_t(dom)], i);
      moved += (before.row(i) - after[std::size_t(dom)].row(i)).norm() > 1e-6;
      if (dom != fixedDomain) {
        EXPECT_LT(std::abs(ellipsoidDistance(after[std::size_t(dom)].row(i).transpose(), radiiOf(dom))), 0.05)
            << "domain " << dom << " particle " << i;
      }
    }
    if (dom == fixedDomain)
      EXPECT_EQ(unchanged, kParticles) << "fixed domain " << dom << ": " << kParticles - unchanged << " particles changed";
    else
      EXPECT_GT(moved, kParticles / 2) << "domain " << dom << ": only " << moved << " particles moved";
  }
}

// --resume keeps the fixed landmarks: interrupted inside the optimization and resumed, the run
// ends in the same files as the uninterrupted one, and the fixed particles never moved.
TEST(FixedParticles, FixedLandmarksSurviveResumeBitForBit) {
  const FixedCohort c = makeCohort("fixed-resume");
  const std::vector<std::pair<int, int>> fixed = {{0, 3}, {1, 0}, {2, 31}, {3, 9}};
  std::string list = "<fixed_landmarks>";
  for (const auto& [dom, i] : fixed) list += " " + std::to_string(dom) + " " + std::to_string(i);
  list += " </fixed_landmarks>\n<checkpointing_interval>3</checkpointing_interval>\n";
  const std::string xml = restartXml("out", list);
  optimizeWith(c.dir, xml);
  std::vector<std::string> ref;
  for (int i = 0; i < kShapes; ++i) ref.push_back(readFileBytes(c.dir + "/out/e" + std::to_string(i) + "_local.particles"));
  const std::string refLog = readFileBytes(c.dir + "/out/energy.csv");
  fs::remove_all(c.dir + "/out");
  RunOptions stop;
  stop.stopAfterIterations = 4;
  ASSERT_TRUE(optimizeWith(c.dir, xml, stop).interrupted);
  RunOptions resume;
  resume.resume = true;
  optimizeWith(c.dir, xml, resume);
  for (int i = 0; i < kShapes; ++i)
    EXPECT_EQ(ref[std::size_t(i)], readFileBytes(c.dir + "/out/e" + std::to_string(i) + "_local.particles")) << i;
  EXPECT_EQ(refLog, readFileBytes(c.dir + "/out/energy.csv"));
  for (const auto& [dom, i] : fixed) {
    const PointMatrix before = readParticles(c.startFiles[std::size_t(dom)]);
    const PointMatrix after = readParticles(c.dir + "/out/e" + std::to_string(dom) + "_local.particles");
    EXPECT_TRUE(sameBits(before, after, i)) << "fixed particle " << i << " of domain " << dom << " moved";
  }
}

// The checkpoint itself carries the fixed flags: resumed with a parameter file that no longer
// lists them (a warning says the parameters differ), the particles stay fixed.
TEST(FixedParticles, CheckpointStoresTheFixedFlags) {
  const FixedCohort c = makeCohort("fixed-checkpoint");
  const std::string withFixed = restartXml("out", "<fixed_landmarks>0 5 2 7</fixed_landmarks>\n");
  RunOptions stop;
  stop.stopAfterIterations = 3;
  ASSERT_TRUE(optimizeWith(c.dir, withFixed, stop).interrupted);
  const CheckpointData ck = readCheckpoint(c.dir + "/out/checkpoint.bin");
  ASSERT_EQ(ck.fixedParticles.size(), std::size_t(kShapes));
  EXPECT_EQ(ck.fixedParticles[0], std::vector<int>{5});
  EXPECT_EQ(ck.fixedParticles[2], std::vector<int>{7});
  EXPECT_TRUE(ck.fixedParticles[1].empty());
  RunOptions resume;
  resume.resume = true;
  optimizeWith(c.dir, restartXml("out", ""), resume);
  for (const auto& [dom, i] : std::vector<std::pair<int, int>>{{0, 5}, {2, 7}}) {
    const PointMatrix before = readParticles(c.startFiles[std::size_t(dom)]);
    const PointMatrix after = readParticles(c.dir + "/out/e" + std::to_string(dom) + "_local.particles");
    EXPECT_TRUE(sameBits(before, after, i)) << "fixed particle " << i << " of domain " << dom << " moved";
  }
}
