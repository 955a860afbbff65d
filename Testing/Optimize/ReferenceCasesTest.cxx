// The reference system's own cases through their unchanged XML files (notes §6.1): the sphere
// test (largest PCA eigenvalue < 100, particles on the zero level set) and the cutting-plane and
// sphere-constraint setups (zero particles on the wrong side). Their .nrrd DTs are made here
// (binary spheres -> signed Maurer distance -> Gaussian blur), as the reference test does.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "OptimizeTestSupport.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/OptimizeRun.h"
#include "pssm/Particles/Constraints.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {
const std::string kData = std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks";

/// Copy `xml` into a fresh folder beside the four sphere DTs it names: from the reference
/// segmentations (centred at (50,50,50)), or, for the constraint setups whose groomed inputs were
/// centred at the origin (their planes and spheres are), analytic spheres of the same radii there.
std::string prepare(const std::string& name, const std::string& xml, bool originCentred = false) {
  const std::string dir = freshDirectory(name);
  fs::copy_file(xml, dir + "/" + fs::path(xml).filename().string());
  for (int r : {10, 20, 30, 40}) {
    const std::string out = dir + "/sphere" + std::to_string(r) + "_DT.nrrd";
    if (originCentred)
      writeAnalyticDT<3>(out, 100, 1.0, [r](const PointD<3>& x) { return x.norm() - double(r); });
    else
      distanceFromSegmentation(kData + "/sphere/sphere" + std::to_string(r) + ".nrrd", out);
  }
  return dir + "/" + fs::path(xml).filename().string();
}

RunSummary run(const std::string& xml) { return runParameterFile(xml); }
}  // namespace

TEST(ReferenceCases, SphereXmlLargestEigenvalueBelow100AndOnTheZeroSet) {
  const std::string xml = prepare("ref-sphere", kData + "/sphere/sphere.xml");
  const RunSummary s = run(xml);
  ASSERT_EQ(s.worldFiles.size(), 4u);
  const Vector ev = pcaEigenvalues(s.worldFiles);
  std::cout << "[measure] sphere.xml largest PCA eigenvalue " << ev[0] << " (reference bar 100)\n";
  EXPECT_LT(ev[0], 100.0);
  double worst = 0;
  for (std::size_t i = 0; i < s.localFiles.size(); ++i) {
    const PointMatrix p = readParticles(s.localFiles[i]);
    EXPECT_EQ(p.rows(), 32);
    const std::string dt = fs::path(xml).parent_path().string() + "/sphere" + std::to_string(10 * (i + 1)) + "_DT.nrrd";
    for (double v : sampleImageLinear(dt, p)) worst = std::max(worst, std::abs(v));
  }
  std::cout << "[measure] sphere.xml worst |DT| at a particle (trilinear) " << worst << " voxel\n";
  EXPECT_LT(worst, 0.05);
}

namespace {
void expectConstraintsHold(const std::string& xmlPath) {
  const Parameters p = parseParameterFile(xmlPath, optimizeParameterTable());
  const OptimizeSettings st = optimizeSettingsFrom(p);
  const RunSummary s = run(xmlPath);
  int wrong = 0, total = 0;
  double minDistance = 1e30;
  for (std::size_t dom = 0; dom < s.localFiles.size(); ++dom) {
    ConstraintSet<3> cs;
    for (const auto& pl : st.planes[dom]) cs.planes.push_back(PlaneConstraint<3>::fromPointNormal(pl.point, pl.normal));
    for (const auto& sp : st.spheres[dom]) cs.spheres.push_back(SphereConstraint<3>::fromSignedRadius(sp.center, sp.radius));
    const PointMatrix pts = readParticles(s.localFiles[dom]);
    for (Eigen::Index k = 0; k < pts.rows(); ++k) {
      const double d = cs.minSignedDistance(pts.row(k).transpose());
      minDistance = std::min(minDistance, d);
      wrong += d < 0;
      ++total;
    }
  }
  std::cout << "[measure] " << fs::path(xmlPath).filename().string() << ": " << wrong << " of " << total
            << " particles on the wrong side; smallest signed distance " << minDistance << "\n";
  EXPECT_EQ(wrong, 0);
}
}  // namespace

TEST(ReferenceCases, CuttingPlaneXmlZeroParticlesOnTheWrongSide) {
  expectConstraintsHold(prepare("ref-cutting-plane", kData + "/xml/cutting_plane_multi/cutting_plane.xml", true));
}

TEST(ReferenceCases, SphereConstraintXmlZeroParticlesOnTheWrongSide) {
  expectConstraintsHold(prepare("ref-sphere-constraint", kData + "/xml/sphere_constraint/sphere_constraint.xml", true));
}

// The reference's use_normals case (notes §6.1): mesh_based_attributes 1, use_xyz 0, use_normals 1,
// attribute scales 1: the correspondence term sees only the world unit normals. Its bar:
// lambda_1 > 2500 (the spheres' sizes 10..40, Procrustes scaling off) and lambda_2 < 300 (the
// particles agree in direction across the spheres). With no positions in the correspondence an
// unset split_placement is the consensus split (the coverage split maps particles between shapes by
// position), so the file runs unchanged and the bar holds; forcing the coverage split
// (split_placement 1) gave lambda_2 333: each sphere's 16 particles settle into their own sampling
// minimum and the weak normal term (scale 1, alpha 10 -> 1) does not pull them together
// (docs/algorithms/normal-entropy.md). Both runs are measured.
TEST(ReferenceCases, UseNormalsXmlEigenvaluesAboveAndBelowTheReferenceBar) {
  const std::string xml = prepare("ref-use-normals", kData + "/xml/use_normals/use_normals.xml");
  const RunSummary unchanged = run(xml);
  ASSERT_EQ(unchanged.worldFiles.size(), 4u);
  const Vector ev = pcaEigenvalues(unchanged.worldFiles);
  std::cout << "[measure] use_normals.xml unchanged: lambda_1 " << ev[0] << " (bar > 2500), lambda_2 " << ev[1]
            << " (bar < 300)\n";
  EXPECT_GT(ev[0], 2500.0);
  EXPECT_LT(ev[1], 300.0);
  {
    std::ofstream(xml, std::ios::app) << "\n<split_placement>1</split_placement>\n";
  }
  const RunSummary coverage = run(xml);
  const Vector ev1 = pcaEigenvalues(coverage.worldFiles);
  std::cout << "[measure] use_normals.xml with split_placement 1 (coverage split): lambda_1 " << ev1[0]
            << ", lambda_2 " << ev1[1] << "\n";
  EXPECT_GT(ev1[0], 2500.0);
}
