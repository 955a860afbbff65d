// The side-by-side anchor of issue 9 (LABEL slow): ten groomed ellipsoids with the reference
// optimizer's params.xml and output (Testing/data/anchor-ellipsoids, see its PROVENANCE.md). The
// parameter file runs unchanged (in a copy of the folder), and ParticleSSM must do at least as
// well as the reference on its own figures:
//  * variance outside the two leading PCA modes of the world particles (the run's own Procrustes
//    with scaling; three radii minus scale leave two true modes) <= the reference's 0.95%;
//  * nearest-neighbour spacing CV (per shape std / mean of every local particle's distance to its
//    nearest other particle, population std; mean over shapes) <= the reference's 0.104;
//  * mean |DT| at the local particles (trilinear in the DT itself) <= 0.05 voxel;
//  * compactness (fraction of variance in two modes) that does not fall by more than 0.05
//    percentage points from relative_weighting 10 to 30 to 100.
// The measures are first applied to the reference's own particle files, which must reproduce the
// figures of the data README (0.947% outside two modes, CV 0.104, |DT| 0.000).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "OptimizeTestSupport.h"
#include "pssm/IO/ParticleFile.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {
const std::string kData = std::string(PSSM_SOURCE_DIR) + "/Testing/data/anchor-ellipsoids";
constexpr int kShapes = 10;

std::string stem(int i) { return std::string("ellipsoid_0") + std::to_string(i) + "_DT"; }

std::vector<std::string> referenceFiles(const std::string& kind) {
  std::vector<std::string> out;
  for (int i = 0; i < kShapes; ++i) out.push_back(kData + "/reference-out/" + stem(i) + "_" + kind + ".particles");
  return out;
}

std::vector<std::string> dtFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (int i = 0; i < kShapes; ++i) out.push_back(dir + "/dt/" + stem(i) + ".nrrd");
  return out;
}

/// A copy of the anchor folder's inputs (dt/, params.xml) in a fresh temp folder, with
/// <relative_weighting> replaced when `weight` is given; returns the copied params.xml.
std::string prepare(const std::string& name, const std::string& weight = "") {
  const std::string dir = freshDirectory(name);
  fs::copy(kData + "/dt", dir + "/dt");
  std::string xml = readFileBytes(kData + "/params.xml");
  if (!weight.empty()) {
    const std::string open = "<relative_weighting>", close = "</relative_weighting>";
    const auto a = xml.find(open), b = xml.find(close);
    if (a == std::string::npos || b == std::string::npos) throw std::runtime_error("params.xml: no <relative_weighting>");
    xml = xml.substr(0, a + open.size()) + weight + xml.substr(b);
  }
  std::ofstream(dir + "/params.xml") << xml;
  return dir + "/params.xml";
}

}  // namespace

TEST(AnchorEllipsoids, MeasuresReproduceTheReferenceFigures) {
  // the reference's own output: proves the measures before they judge ParticleSSM
  Vector modes;
  const double outside = varianceOutsideTwoModes(referenceFiles("world"), &modes);
  const double cv = spacingCV(referenceFiles("local"));
  const double dt = meanAbsDT(referenceFiles("local"), dtFiles(kData));
  std::cout << "[measure] reference: modes " << modes.transpose()
            << " %; outside two modes " << 100 * outside << "%, spacing CV " << cv << ", mean |DT| " << dt << "\n";
  EXPECT_NEAR(100 * outside, 0.947, 0.01);
  EXPECT_NEAR(cv, 0.104, 0.001);
  EXPECT_LT(dt, 0.0005);
}

TEST(AnchorEllipsoids, ParamsXmlUnchangedAtLeastAsCompactAsTheReference) {
  // byte-identical parameter file (the copy is only there to keep out/ away from the sources)
  const std::string xml = prepare("anchor");
  ASSERT_EQ(readFileBytes(xml), readFileBytes(kData + "/params.xml"));
  const RunSummary s = runParameterFile(xml);
  ASSERT_EQ(s.worldFiles.size(), std::size_t(kShapes));
  Vector modes;
  const double outside = varianceOutsideTwoModes(s.worldFiles, &modes);
  const double cv = spacingCV(s.localFiles);
  const double dt = meanAbsDT(s.localFiles, dtFiles(fs::path(xml).parent_path().string()));
  std::cout << "[measure] ParticleSSM on anchor params.xml: modes "
            << modes.transpose() << " %; outside two modes " << 100 * outside
            << "% (reference 0.947%), spacing CV " << cv << " (reference 0.104), mean |DT| " << dt
            << " voxel, final coverage " << s.finalCoverage << ", iterations " << s.totalIterations << "\n";
  for (const auto& ph : s.phases) std::cout << "[measure]   " << ph.name << ": coverage " << ph.coverage << "\n";
  EXPECT_LE(100 * outside, 0.95);
  EXPECT_LE(cv, 0.104);
  EXPECT_LE(dt, 0.05);
}

TEST(AnchorEllipsoids, CompactnessDoesNotFallAsRelativeWeightingRises) {
  std::vector<double> f2;
  for (const char* w : {"10", "30", "100"}) {
    const RunSummary s = runParameterFile(prepare(std::string("anchor-w") + w, w));
    f2.push_back(1 - varianceOutsideTwoModes(s.worldFiles));
    std::cout << "[measure] relative_weighting " << w << ": outside two modes " << 100 * (1 - f2.back()) << "%\n";
  }
  for (std::size_t k = 1; k < f2.size(); ++k)
    EXPECT_GE(100 * f2[k], 100 * f2[k - 1] - 0.05) << "weight step " << k;
}
