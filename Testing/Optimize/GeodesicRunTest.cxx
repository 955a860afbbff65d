// pssm-optimize with geodesics_enabled (issue 12, item 2): on mesh and image domains the final
// updates use geodesic distances and the particles stay on the surface; on a shape with a thin
// slot the neighbour pairs that reach across the gap (Euclidean within the kernel support,
// geodesically beyond it) are there without geodesics and gone with them; byte-identical for 1
// and 2 threads and on resume; 2D and bad values refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "MeshShapes.h"
#include "OptimizeTestSupport.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Threads.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;

namespace {

Vector3 radiiOf(int i) { return Vector3(8.0 + 1.0 * i, 7.0, 6.0 + 0.5 * (i % 2)); }

std::string writeEllipsoidMesh(const std::string& dir, int i) {
  TriangleMesh m = pssm::testing::icosphere(14, 1.0);
  const Vector3 r = radiiOf(i);
  for (int v = 0; v < m.numVertices(); ++v) m.V.row(v) = m.V.row(v).cwiseProduct(r.transpose());
  const std::string f = dir + "/mell" + std::to_string(i) + ".ply";
  writeMesh(f, m);
  return f;
}

/// An ellipsoid with a thin slot cut in from +x: the slab |z| < gap/2, x > 1 removed, so two
/// sheets face each other across `gap` (constructive solid geometry of signed distances).
std::string writeSlottedDT(const std::string& dir, int i, double gap) {
  const std::string f = dir + "/slot" + std::to_string(i) + ".nrrd";
  const Vector3 r = radiiOf(i);
  writeAnalyticDT<3>(f, 48, 0.5, [&](const PointD<3>& x) {
    const double body = ellipsoidDistance(x, r);
    const double slot = std::max(std::abs(x.z()) - gap / 2, 1.0 - x.x());  // < 0 inside the slab
    return std::max(body, -slot);
  });
  return f;
}

const std::string kGeodesicSchedule =
    "<number_of_particles>256</number_of_particles>\n<iterations_per_split>60</iterations_per_split>\n"
    "<optimization_iterations>60</optimization_iterations>\n<starting_regularization>10</starting_regularization>\n"
    "<ending_regularization>1</ending_regularization>\n<procrustes_scaling>0</procrustes_scaling>\n"
    "<save_init_splits>0</save_init_splits>\n";

}  // namespace

TEST(GeodesicRun, MeshDomainsEndWithEveryUpdateGeodesic) {
  const std::string dir = freshDirectory("geo-mesh");
  std::vector<std::string> inputs;
  for (int i = 0; i < 3; ++i) inputs.push_back(writeEllipsoidMesh(dir, i));
  const RunSummary s = runXml(dir, inputsXml(inputs, kGeodesicSchedule + "<geodesics_enabled>1</geodesics_enabled>\n"));
  ASSERT_EQ(s.geodesics.size(), 3u);
  ASSERT_GT(s.finalUpdates, 0);
  std::cout << "[measure] geodesic mesh run: final updates geodesic " << s.finalIntrinsicUpdates << " of "
            << s.finalUpdates << "; table " << s.geodesics[0].vertices << " vertices, radius "
            << s.geodesics[0].tableRadius << ", " << s.geodesics[0].pairs << " pairs, "
            << s.geodesics[0].lookupBytes / 1048576.0 << " MiB, " << s.geodesics[0].buildSeconds << " s\n";
  // the table radius covers the final kernel support of (almost) every particle
  EXPECT_GE(double(s.finalIntrinsicUpdates), 0.95 * double(s.finalUpdates));
  for (int i = 0; i < 3; ++i) {
    const MeshSurfaceDomain dom(inputs[std::size_t(i)]);
    const PointMatrix p = readParticles(s.localFiles[std::size_t(i)]);
    EXPECT_EQ(p.rows(), 256);
    for (Eigen::Index k = 0; k < p.rows(); ++k) EXPECT_LT(dom.locate(p.row(k).transpose()).distance, 1e-9);
    EXPECT_EQ(s.geodesics[std::size_t(i)].acrossGap, 0);  // a convex shape has no gap
    EXPECT_GT(s.geodesics[std::size_t(i)].interactions, 256);
  }
}

TEST(GeodesicRun, ThinSlotPairsAcrossTheGapGoAwayWithGeodesics) {
  const std::string dir = freshDirectory("geo-slot");
  std::vector<std::string> inputs;
  for (int i = 0; i < 2; ++i) inputs.push_back(writeSlottedDT(dir, i, 1.0));
  const std::string base = kGeodesicSchedule + "<geodesic_shortcut_report>1</geodesic_shortcut_report>\n";
  const RunSummary e = runXml(dir, inputsXml(inputs, base));
  const RunSummary g = runXml(dir, inputsXml(inputs, base + "<geodesics_enabled>1</geodesics_enabled>\n"));
  // the table for every detour of 1.5x and more (the gap definition): none is used
  const RunSummary t = runXml(dir, inputsXml(inputs, base + "<geodesics_enabled>1</geodesics_enabled>\n"
                                                            "<geodesic_chord_tolerance>0.25</geodesic_chord_tolerance>\n"));
  ASSERT_EQ(e.geodesics.size(), 2u);
  ASSERT_EQ(g.geodesics.size(), 2u);
  ASSERT_EQ(t.geodesics.size(), 2u);
  long long gapE = 0, usedE = 0, gapG = 0, usedG = 0, allE = 0, allG = 0, usedT = 0;
  for (int i = 0; i < 2; ++i) {
    gapE += e.geodesics[std::size_t(i)].acrossGap;
    usedE += e.geodesics[std::size_t(i)].acrossGapUsed;
    allE += e.geodesics[std::size_t(i)].interactions;
    gapG += g.geodesics[std::size_t(i)].acrossGap;
    usedG += g.geodesics[std::size_t(i)].acrossGapUsed;
    allG += g.geodesics[std::size_t(i)].interactions;
    usedT += t.geodesics[std::size_t(i)].acrossGapUsed;
  }
  std::cout << "[measure] slotted ellipsoids, gap 1: Euclidean run " << usedE << " of " << allE
            << " interactions across the gap (" << gapE << " pairs); geodesic run " << usedG << " of " << allG
            << " (" << gapG << " pairs); geodesic updates " << g.finalIntrinsicUpdates << " of " << g.finalUpdates
            << "; chord tolerance 0.25: " << usedT << "\n";
  EXPECT_GT(usedE, 20);
  EXPECT_EQ(usedE, gapE);  // a Euclidean run uses every pair within its radius
  // default tolerance 1: detours between 1.5x and 2x keep the chord (measured 197 of 1454)
  EXPECT_LT(usedG, usedE / 5);
  EXPECT_EQ(usedT, 0);
  // particles are on the distance transform's zero level set in every run
  for (const RunSummary* r : {&e, &g, &t})
    for (int i = 0; i < 2; ++i) {
      const std::vector<double> v = sampleImageLinear(inputs[std::size_t(i)], readParticles(r->localFiles[std::size_t(i)]));
      for (double d : v) EXPECT_LT(std::abs(d), 0.1);
    }
}

TEST(GeodesicRun, ByteIdenticalForOneAndTwoThreadsAndResumeIsTheSame) {
  const std::string dir = freshDirectory("geo-threads");
  std::vector<std::string> inputs;
  for (int i = 0; i < 3; ++i) inputs.push_back(writeEllipsoidMesh(dir, i));
  const std::string xml = inputsXml(inputs, kSmallSchedule + "<geodesics_enabled>1</geodesics_enabled>\n");
  auto outputs = [&] {
    std::vector<std::string> out;
    for (int i = 0; i < 3; ++i)
      for (const char* kind : {"_local.particles", "_world.particles"})
        out.push_back(readFileBytes(dir + "/out/mell" + std::to_string(i) + kind));
    out.push_back(readFileBytes(dir + "/out/energy.csv"));
    return out;
  };
  const auto runs = outputsAcrossThreadsAndResumes(dir, xml, outputs, {9L, 15L});
  const auto& one = runs.front();
  for (std::size_t k = 1; k < runs.size(); ++k) EXPECT_EQ(one, runs[k]) << (k == 1 ? "2 threads" : "resume");
  // and geodesics change the run (the distances are used)
  runXml(dir, inputsXml(inputs, kSmallSchedule));
  EXPECT_NE(one, outputs());
}

TEST(GeodesicRun, TwoDimensionalAndBadValuesAreRefusedNamingTheTag) {
  const std::string dir = freshDirectory("geo-bad");
  const std::string f = dir + "/circle.nrrd";
  writeAnalyticDT<2>(f, 32, 1.0, [](const PointD<2>& x) { return x.norm() - 8.0; });
  try {
    runXml(dir, inputsXml({f}, kSmallSchedule + "<geodesics_enabled>1</geodesics_enabled>\n"));
    FAIL() << "2D geodesics accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("<geodesics_enabled> needs 3D domains"), std::string::npos) << e.what();
  }
  const std::string m = writeEllipsoidMesh(dir, 0);
  try {
    runXml(dir, inputsXml({m}, kSmallSchedule + "<geodesics_enabled>1</geodesics_enabled>\n"
                                                "<geodesic_interpolation>cubic</geodesic_interpolation>\n"));
    FAIL() << "unknown interpolation accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("<geodesic_interpolation> 'cubic' is not one of: trilateration, two_layer"),
              std::string::npos)
        << e.what();
  }
}
