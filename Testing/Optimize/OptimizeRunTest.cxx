// End-to-end runs on small generated cohorts: constraints hold, outputs are complete,
// byte-identical for any thread count, resume = uninterrupted run, any particle count works.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "OptimizeTestSupport.h"
#include "pssm/Common/Threads.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/OptimizeRun.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {
// Four small ellipsoids (32^3 voxels of 1.0), radii varying along x.
std::vector<std::string> makeEllipsoids(const std::string& dir, int n) {
  std::vector<std::string> files;
  for (int i = 0; i < n; ++i) {
    const Vector3 r(8.0 + 1.0 * i, 7.0, 6.0 + 0.5 * (i % 2));
    const std::string f = dir + "/ell" + std::to_string(i) + ".nrrd";
    writeAnalyticDT<3>(f, 32, 1.0, [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
    files.push_back(f);
  }
  return files;
}

}  // namespace

TEST(OptimizeRun, HundredParticlesOnTheSurfaceWithAllOutputs) {
  const std::string dir = freshDirectory("hundred");
  const auto inputs = makeEllipsoids(dir, 4);
  const RunSummary s = runXml(dir, inputsXml(inputs, kSmallSchedule));
  EXPECT_EQ(s.particles, std::vector<int>{100});
  EXPECT_EQ(s.phases.size(), 8u);  // 7 split rounds (1->2->...->64->100) + optimize
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string stem = dir + "/out/ell" + std::to_string(i) + "_";
    const PointMatrix local = readParticles(stem + "local.particles");
    ASSERT_EQ(local.rows(), 100);
    const PointMatrix world = readParticles(stem + "world.particles");
    EXPECT_EQ(world.rows(), 100);
    const Vector3 r(8.0 + 1.0 * double(i), 7.0, 6.0 + 0.5 * double(i % 2));
    for (Eigen::Index k = 0; k < local.rows(); ++k)
      EXPECT_LT(std::abs(ellipsoidDistance(local.row(k).transpose(), r)), 0.05) << "particle " << k;
  }
  EXPECT_EQ(readTransformFile(dir + "/out/transform").size(), 4u);
  const std::string log = readFileBytes(dir + "/out/energy.csv");
  EXPECT_EQ(log.rfind("phase,iteration,sampling_energy,correspondence_energy,total_energy,alpha,mean_step,rejected", 0), 0u);
  EXPECT_NE(log.find("\noptimize,11,"), std::string::npos);
  const auto json = nlohmann::json::parse(readFileBytes(dir + "/out/optimize_summary.json"));
  EXPECT_EQ(json.at("final_alpha").get<double>(), 0.1);  // alpha reaches its end, bit for bit
  EXPECT_EQ(json.at("parameters").at("number_of_particles"), "100");
  EXPECT_EQ(json.at("dimension"), 3);
  EXPECT_EQ(json.at("shapes"), 4);
  EXPECT_EQ(json.at("particles_per_domain"), nlohmann::json::array({100}));
  ASSERT_EQ(json.at("phases").size(), s.phases.size());
  long iterations = 0;
  for (std::size_t i = 0; i < s.phases.size(); ++i) {
    EXPECT_EQ(json["phases"][i].at("name"), s.phases[i].name);
    EXPECT_EQ(json["phases"][i].at("iterations"), s.phases[i].iterations);
    iterations += s.phases[i].iterations;
  }
  EXPECT_EQ(json.at("phases").back().at("name"), "optimize");
  EXPECT_EQ(json.at("total_iterations").get<long>(), s.totalIterations);
  EXPECT_EQ(json.at("total_iterations").get<long>(), iterations);
  EXPECT_EQ(json.at("final_sampling_energy").get<double>(), s.finalSamplingEnergy);
  EXPECT_EQ(json.at("final_coverage").get<double>(), s.finalCoverage);
}

TEST(OptimizeRun, ByteIdenticalForOneAndTwoThreads) {
  const std::string dir = freshDirectory("threads");
  const auto inputs = makeEllipsoids(dir, 4);
  const std::string xml = inputsXml(inputs, kSmallSchedule);
  setThreadCount(1);
  runXml(dir, xml);
  std::vector<std::string> one;
  for (std::size_t i = 0; i < inputs.size(); ++i) one.push_back(readFileBytes(dir + "/out/ell" + std::to_string(i) + "_world.particles"));
  const std::string log1 = readFileBytes(dir + "/out/energy.csv");
  setThreadCount(2);
  runXml(dir, xml);
  setThreadCount(0);
  for (std::size_t i = 0; i < inputs.size(); ++i)
    EXPECT_EQ(one[i], readFileBytes(dir + "/out/ell" + std::to_string(i) + "_world.particles")) << i;
  EXPECT_EQ(log1, readFileBytes(dir + "/out/energy.csv"));
}

TEST(OptimizeRun, ResumeEndsInTheSameFiles) {
  const std::string dir = freshDirectory("resume");
  const auto inputs = makeEllipsoids(dir, 4);
  const std::string xml = inputsXml(inputs, kSmallSchedule);
  runXml(dir, xml);
  std::vector<std::string> ref;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    ref.push_back(readFileBytes(dir + "/out/ell" + std::to_string(i) + "_local.particles"));
    ref.push_back(readFileBytes(dir + "/out/ell" + std::to_string(i) + "_world.particles"));
  }
  const std::string refLog = readFileBytes(dir + "/out/energy.csv");
  const std::string refT = readFileBytes(dir + "/out/transform");
  for (long stopAt : {20L, 45L, 50L}) {  // inside a split round, inside the optimization, at its boundary
    EXPECT_TRUE(runInterrupted(dir, xml, stopAt));
    EXPECT_FALSE(fs::exists(dir + "/out/ell0_world.particles"));
    resumeRun(dir, xml);
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      EXPECT_EQ(ref[2 * i], readFileBytes(dir + "/out/ell" + std::to_string(i) + "_local.particles")) << stopAt;
      EXPECT_EQ(ref[2 * i + 1], readFileBytes(dir + "/out/ell" + std::to_string(i) + "_world.particles")) << stopAt;
    }
    EXPECT_EQ(refLog, readFileBytes(dir + "/out/energy.csv")) << stopAt;
    EXPECT_EQ(refT, readFileBytes(dir + "/out/transform")) << stopAt;
  }
}

TEST(OptimizeRun, CuttingPlaneAndSphereKeepEveryParticleOnTheAllowedSide) {
  const std::string dir = freshDirectory("constraints");
  std::vector<std::string> inputs;
  for (int i = 0; i < 3; ++i) {
    const double r = 9.0 + i;
    inputs.push_back(dir + "/sph" + std::to_string(i) + ".nrrd");
    writeAnalyticDT<3>(inputs.back(), 32, 1.0, [&](const PointD<3>& x) { return x.norm() - r; });
  }
  // plane z >= 2 (points (0,0,2), (1,0,2), (0,1,2): normal +z); sphere of radius 4 around (0,0,r): keep outside
  std::string extra = kSmallSchedule + "<num_planes_per_input>1 1 1</num_planes_per_input>\n<cutting_planes>\n";
  for (int i = 0; i < 3; ++i) extra += "0 0 2 1 0 2 0 1 2\n";
  extra += "</cutting_planes>\n<spheres_per_domain>1 1 1</spheres_per_domain>\n<sphere_radii>4 4 4</sphere_radii>\n"
           "<sphere_centers>0 0 9 0 0 10 0 0 11</sphere_centers>\n";
  runXml(dir, inputsXml(inputs, extra));
  for (int i = 0; i < 3; ++i) {
    const PointMatrix p = readParticles(dir + "/out/sph" + std::to_string(i) + "_local.particles");
    ASSERT_EQ(p.rows(), 100);
    int wrong = 0;
    double minPlane = 1e9, minSphere = 1e9;
    for (Eigen::Index k = 0; k < p.rows(); ++k) {
      const Vector3 x = p.row(k).transpose();
      minPlane = std::min(minPlane, x.z() - 2.0);
      minSphere = std::min(minSphere, (x - Vector3(0, 0, 9.0 + i)).norm() - 4.0);
      wrong += (x.z() < 2.0) || ((x - Vector3(0, 0, 9.0 + i)).norm() < 4.0);
    }
    EXPECT_EQ(wrong, 0) << "shape " << i << " min plane distance " << minPlane << " min sphere distance " << minSphere;
    EXPECT_GT(minPlane, 0.0);
    EXPECT_GT(minSphere, 0.0);
  }
}

TEST(OptimizeRun, InitializeOnlyAndPointFilesRestart) {
  const std::string dir = freshDirectory("init");
  const auto inputs = makeEllipsoids(dir, 3);
  const std::string path = dir + "/params.xml";
  std::ofstream(path) << inputsXml(inputs, kSmallSchedule + "<output_points_prefix>v14/pts</output_points_prefix>\n");
  const Parameters p = parseParameterFile(path, optimizeParameterTable());
  RunOptions o;
  o.initializeOnly = true;
  o.showProgress = false;
  const RunSummary s = runOptimization(optimizeSettingsFrom(p), p, o);
  EXPECT_EQ(s.phases.size(), 7u);
  const auto summary = nlohmann::json::parse(readFileBytes(dir + "/out/initialize_summary.json"));
  ASSERT_EQ(summary.at("phases").size(), 7u);
  for (const auto& phase : summary["phases"]) EXPECT_NE(phase.at("name"), "optimize");
  EXPECT_EQ(summary.at("parameters").at("output_points_prefix"), "v14/pts");
  // v1.4 outputs: <prefix>.<domain>.lpts / .wpts, the same points as the .particles files
  EXPECT_EQ(readFileBytes(dir + "/out/v14/pts.2.lpts"), readFileBytes(dir + "/out/ell2_local.particles"));
  EXPECT_EQ(readFileBytes(dir + "/out/v14/pts.2.wpts"), readFileBytes(dir + "/out/ell2_world.particles"));
  // optimize only (processing_mode -2) from those points
  std::string extra = kSmallSchedule + "<processing_mode>-2</processing_mode>\n<point_files>\n";
  for (int i = 0; i < 3; ++i) extra += "out/ell" + std::to_string(i) + "_local.particles\n";
  extra += "</point_files>\n";
  std::string xml = inputsXml(inputs, extra);
  xml.replace(xml.find("<output_dir>out"), 15, "<output_dir>out2");
  const RunSummary s2 = runXml(dir, xml);
  ASSERT_EQ(s2.phases.size(), 1u);
  EXPECT_EQ(s2.phases[0].name, "optimize");
  EXPECT_EQ(readParticles(dir + "/out2/ell0_local.particles").rows(), 100);
}

TEST(OptimizeCli, BadParameterFileExitsWith2NamingFileAndLine) {
  const std::string dir = freshDirectory("cli");
  std::ofstream(dir + "/bad.xml") << "<?xml version=\"1.0\" ?>\n<number_of_particles>32</number_of_particles>\n"
                                     "<domains_per_shape>2</domains_per_shape>\n<inputs>missing.nrrd</inputs>\n";
  const std::string cmd = std::string(PSSM_TOOL_DIR) + "/pssm-optimize " + dir + "/bad.xml 2> " + dir + "/err.txt";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = readFileBytes(dir + "/err.txt");
  EXPECT_NE(err.find("pssm-optimize: error: " + dir + "/bad.xml:2: <number_of_particles> has 1 entries but "
                     "<domains_per_shape> is 2"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("input file '" + dir + "/missing.nrrd' does not exist"), std::string::npos) << err;
}

// A particle index that does not exist (known only once the inputs are read) is a bad input:
// exit 2 with the tag in the message, not exit 1 from std::out_of_range.
TEST(OptimizeCli, OutOfRangeFixedLandmarkExitsWith2) {
  const std::string dir = freshDirectory("cli-index");
  const auto inputs = makeEllipsoids(dir, 2);
  std::ofstream(dir + "/p.xml") << inputsXml(inputs, kSmallSchedule + "<fixed_landmarks>1 40</fixed_landmarks>\n");
  const std::string cmd = std::string(PSSM_TOOL_DIR) + "/pssm-optimize --quiet " + dir + "/p.xml 2> " + dir + "/err.txt";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string err = readFileBytes(dir + "/err.txt");
  EXPECT_NE(err.find("<fixed_landmarks>: domain 1 has no particle 40"), std::string::npos) << err;
}

TEST(OptimizeCli, InitializeRunsTheSplitsOnly) {
  const std::string dir = freshDirectory("cli-init");
  const auto inputs = makeEllipsoids(dir, 2);
  std::ofstream(dir + "/p.xml") << inputsXml(inputs, kSmallSchedule);
  const std::string cmd = std::string(PSSM_TOOL_DIR) + "/pssm-initialize --quiet " + dir + "/p.xml";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(readParticles(dir + "/out/ell1_world.particles").rows(), 100);
  EXPECT_TRUE(fs::exists(dir + "/out/initialize_summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/out/optimize_summary.json"));
}
