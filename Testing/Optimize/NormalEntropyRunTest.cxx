// The surface-normal entropy in a run (issue 12 item 3; docs/algorithms/normal-entropy.md): on
// the same inputs and schedule, with the term on the spread of each particle's normals across
// the shapes (RMS geodesic distance to their Karcher mean) is smaller than with it off; the same
// through pssm-optimize's file layer with <normal_entropy>, and the reference's attributes
// (<mesh_based_attributes>, <use_xyz>, <use_normals>, <attribute_scales>) run.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "OptimizeTestSupport.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/Schedule.h"
#include "pssm/Particles/ImplicitSurfaceDomain.h"

using namespace pssm;
using namespace pssm::test;

namespace {

Vector3 radiiOf(int s) { return Vector3(9.0 + s, 8.0 - 0.6 * s, 6.0 + 0.8 * s); }

ParticleSystem<3> ellipsoids(int shapes) {
  ParticleSystem<3> ps(shapes, 1);
  for (int s = 0; s < shapes; ++s) {
    const Vector3 r = radiiOf(s);
    const auto g = ScalarGrid<3>::sample({34, 34, 34}, PointD<3>::Ones(), PointD<3>::Constant(-16.5),
                                         [&](const PointD<3>& x) { return ellipsoidDistance(x, r); });
    ps.setDomain(s, std::make_shared<ImplicitSurfaceDomain<3>>(g));
  }
  return ps;
}

/// Mean over particles of the RMS angle (degrees) between a particle's world normals and their
/// Karcher mean.
double normalSpreadDegrees(const ParticleSystem<3>& ps) {
  double sum = 0;
  const int n = ps.numParticles(0);
  for (int i = 0; i < n; ++i) {
    std::vector<PointD<3>> normals;
    for (int s = 0; s < ps.numShapes(); ++s) normals.push_back(NormalLogMapFeature<3>::worldNormal(ps, s, i));
    const PointD<3> mu = karcherMean<3>(normals);
    double ss = 0;
    for (const auto& v : normals) ss += sphereLog<3>(mu, v).squaredNorm();
    sum += std::sqrt(ss / double(normals.size()));
  }
  return sum / n * 180.0 / M_PI;
}

ScheduleOptions shortSchedule(double normalEntropy) {
  ScheduleOptions o;
  o.numberOfParticles = {32};
  o.iterationsPerSplit = 30;
  o.optimizationIterations = 150;
  o.procrustesInterval = 5;
  o.startingRegularization = 10;
  o.endingRegularization = 0.1;
  o.normalEntropy = normalEntropy;
  return o;
}

}  // namespace

TEST(NormalEntropyRun, TheTermReducesTheSpreadOfNormalsAcrossShapes) {
  ParticleSystem<3> off = ellipsoids(5), on = ellipsoids(5);
  Schedule<3> a(off, shortSchedule(0.0)), b(on, shortSchedule(1.0));
  EXPECT_EQ(a.phases().back().settings.correspondence->name(), "ensemble_entropy");
  EXPECT_EQ(b.phases().back().settings.correspondence->name(), "ensemble_entropy+ensemble_entropy");
  EXPECT_EQ(b.phases().front().settings.correspondence->name(), "mean_energy+mean_energy");
  a.run();
  b.run();
  const double sOff = normalSpreadDegrees(off), sOn = normalSpreadDegrees(on);
  std::cout << "[measure] 5 ellipsoids, 32 particles: mean RMS normal spread " << sOff << " deg off, " << sOn
            << " deg with normal_entropy 1\n";
  EXPECT_LT(sOn, 0.9 * sOff);
}

TEST(NormalEntropyRun, FileLayerActsOnNormalEntropyAndTheAttributeTags) {
  const std::string dir = freshDirectory("normal-entropy-run");
  std::vector<std::string> inputs;
  for (int s = 0; s < 4; ++s) {
    inputs.push_back(dir + "/e" + std::to_string(s) + ".nrrd");
    const Vector3 r = radiiOf(s);
    writeAnalyticDT<3>(inputs.back(), 34, 1.0, [r](const PointD<3>& x) { return ellipsoidDistance(x, r); });
  }
  const std::string schedule =
      "<number_of_particles>16</number_of_particles>\n<iterations_per_split>20</iterations_per_split>\n"
      "<optimization_iterations>40</optimization_iterations>\n<starting_regularization>10</starting_regularization>\n"
      "<ending_regularization>0.1</ending_regularization>\n<checkpointing_interval>0</checkpointing_interval>\n"
      "<save_init_splits>0</save_init_splits>\n";
  // the runs share output_dir: read each one's particles before the next overwrites them
  auto particlesOf = [](const RunSummary& r) {
    std::vector<PointMatrix> out;
    for (const auto& f : r.localFiles) out.push_back(readParticles(f));
    return out;
  };
  auto largestChange = [](const std::vector<PointMatrix>& a, const std::vector<PointMatrix>& b) {
    double m = 0;
    for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, (a[k] - b[k]).norm());
    return m;
  };
  const auto plain = particlesOf(runXml(dir, inputsXml(inputs, schedule)));
  const auto withNormals = particlesOf(runXml(dir, inputsXml(inputs, schedule + "<normal_entropy>1</normal_entropy>\n")));
  const auto attributes = particlesOf(runXml(
      dir, inputsXml(inputs, schedule + "<mesh_based_attributes>1</mesh_based_attributes>\n<use_xyz>1</use_xyz>\n"
                                        "<use_normals>1</use_normals>\n<attribute_scales>1 1 1 10 10 10</attribute_scales>\n")));
  ASSERT_EQ(plain.size(), 4u);
  ASSERT_EQ(withNormals.size(), 4u);
  ASSERT_EQ(attributes.size(), 4u);
  EXPECT_GT(largestChange(withNormals, plain), 1e-3) << "normal_entropy changed nothing";
  EXPECT_GT(largestChange(attributes, plain), 1e-3) << "the attributes changed nothing";
  // the same settings twice give the same particles (the frame is recomputed, not carried over)
  const auto again = particlesOf(runXml(dir, inputsXml(inputs, schedule + "<normal_entropy>1</normal_entropy>\n")));
  EXPECT_EQ(largestChange(again, withNormals), 0.0);
}
