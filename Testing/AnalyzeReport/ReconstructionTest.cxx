// Thin-plate spline and surface reconstruction: exact interpolation, affine reproduction, and a
// subject reconstructed from its own particles lies on its surface.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <Eigen/Geometry>

#include "ReportTestData.h"
#include "pssm/Analyze/Reconstruction.h"
#include "pssm/Analyze/ReconstructionWarp.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"

namespace fs = std::filesystem;
using namespace pssm;

namespace {

PointMatrix randomPoints(int n, std::mt19937_64& rng, double scale) {
  PointMatrix p(n, 3);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) p(i, d) = scale * (double(rng() >> 11) / 9007199254740992.0 - 0.5);
  return p;
}

// Closest distance from p to triangle abc (region tests on the barycentric projection).
double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, n = ab.cross(ac);
  const double nn = n.squaredNorm();
  if (nn > 0) {
    const Eigen::Vector3d q = p - n * (n.dot(p - a) / nn);
    const double u = (b - q).cross(c - q).dot(n) / nn, v = (c - q).cross(a - q).dot(n) / nn;
    if (u >= 0 && v >= 0 && u + v <= 1) return (p - q).norm();
  }
  auto seg = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& t) {
    const Eigen::Vector3d d = t - s;
    const double l = d.squaredNorm(), h = l > 0 ? std::clamp((p - s).dot(d) / l, 0.0, 1.0) : 0.0;
    return (p - (s + h * d)).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

double distanceToSurface(const Eigen::Vector3d& p, const TriangleMesh& m) {
  double best = std::numeric_limits<double>::infinity();
  for (int f = 0; f < m.numFaces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if ((a - p).norm() - (b - a).norm() - (c - a).norm() > best) continue;  // cannot be closer
    best = std::min(best, pointTriangleDistance(p, a, b, c));
  }
  return best;
}

// Smooth non-affine deformation (voxels): a bend, a wave and a shear.
Eigen::RowVector3d deform(const Eigen::RowVector3d& x) {
  return {x(0) + 0.05 * x(1), x(1) + 0.012 * x(0) * x(0), x(2) + 1.5 * std::sin(x(0) / 8.0)};
}

TriangleMesh ellipsoid(int level) {
  TriangleMesh m = icosphereMesh(level);
  m.V.col(0) *= 20.0;
  m.V.col(1) *= 15.0;
  m.V.col(2) *= 10.0;
  return m;
}

}  // namespace

TEST(ThinPlateSpline, InterpolatesControlPointsExactlyWithoutRegularisation) {
  std::mt19937_64 rng(1);
  const PointMatrix src = randomPoints(60, rng, 10.0), dst = randomPoints(60, rng, 10.0);
  const ThinPlateSpline3 tps(src, 0.0);
  const PointMatrix y = tps.warp(dst, src);
  EXPECT_LT((y - dst).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ThinPlateSpline, RegularisationTradesExactnessForSmoothness) {
  std::mt19937_64 rng(2);
  const PointMatrix src = randomPoints(60, rng, 10.0), dst = randomPoints(60, rng, 10.0);
  const double e = (ThinPlateSpline3(src, 5.0).warp(dst, src) - dst).cwiseAbs().maxCoeff();
  EXPECT_GT(e, 1e-3);
}

TEST(ThinPlateSpline, ReproducesAnAffineMapExactly) {
  std::mt19937_64 rng(3);
  const PointMatrix src = randomPoints(40, rng, 10.0), probe = randomPoints(200, rng, 30.0);
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.1, 0.05, 0.8, 0.2, -0.3, 0.1, 1.5;
  const Eigen::RowVector3d t(3.0, -2.0, 0.5);
  auto affine = [&](const PointMatrix& p) { return PointMatrix((p * A.transpose()).rowwise() + t); };
  for (double lambda : {0.0, 2.0}) {
    const ThinPlateSpline3 tps(src, lambda);
    const Eigen::MatrixXd c = tps.solve(affine(src));
    EXPECT_LT(c.topRows(40).cwiseAbs().maxCoeff(), 1e-9) << "lambda " << lambda;  // no bending part
    EXPECT_LT((tps.apply(c, probe) - affine(probe)).cwiseAbs().maxCoeff(), 1e-9) << "lambda " << lambda;
  }
}

TEST(ThinPlateSpline, RejectsDegenerateInput) {
  PointMatrix src(4, 3);
  src << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;  // coplanar: affine part undetermined
  EXPECT_THROW(ThinPlateSpline3(src, 0.0), NumericalError);
  EXPECT_THROW(ThinPlateSpline3(src.topRows(3), 0.0), InvalidArgument);
  PointMatrix ok(5, 3);
  ok << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  EXPECT_THROW(ThinPlateSpline3(ok, -1.0), InvalidArgument);
  EXPECT_THROW(ThinPlateSpline3(ok, 0.0).solve(ok.topRows(4)), InvalidArgument);
}

TEST(ParticleValues, GaussianInterpolationStaysInRangeAndReproducesConstants) {
  const PointMatrix p = reporttest::fibonacciSphere(100) * 10.0;
  const PointMatrix q = reporttest::fibonacciSphere(333) * 10.0;
  Eigen::VectorXd v(100);
  for (int i = 0; i < 100; ++i) v(i) = double(i % 7) / 6.0;
  const Eigen::MatrixXd out = interpolateParticleValues(p, v, q);
  EXPECT_GE(out.minCoeff(), 0.0);
  EXPECT_LE(out.maxCoeff(), 1.0);
  const Eigen::MatrixXd c = interpolateParticleValues(p, Eigen::VectorXd::Constant(100, 0.25), q);
  EXPECT_LT((c.array() - 0.25).abs().maxCoeff(), 1e-12);
  // At a particle far from the others' Gaussians the value is its own.
  EXPECT_NEAR(interpolateParticleValues(p, v, p.row(3), 1e-3)(0, 0), v(3), 1e-12);
}

TEST(Reconstruction, SubjectFromItsOwnParticlesLiesOnItsSurface) {
  // Subject 0 (template) is an ellipsoid mesh; subject 1 is the same ellipsoid through a known
  // smooth deformation. Particles are 300 template vertices and their images.
  const fs::path dir = fs::path(PSSM_BINARY_DIR) / "Testing" / "AnalyzeReport" / "reconstruction-own";
  fs::create_directories(dir);
  const TriangleMesh tmpl = ellipsoid(4);  // 2562 vertices
  writeMesh((dir / "s0.vtk").string(), tmpl);
  writeMesh((dir / "s1.vtk").string(), tmpl);  // only the template's mesh is read
  const int m = 300, stride = tmpl.numVertices() / m;
  AnalysisResults r;
  r.dims = 3;
  r.particles = m;
  r.particlesPerDomain = {m};
  r.shapes.resize(3 * m, 2);
  for (int j = 0; j < m; ++j) {
    const Eigen::RowVector3d x = tmpl.V.row(j * stride);
    r.shapes.block<3, 1>(3 * j, 0) = x.transpose();
    r.shapes.block<3, 1>(3 * j, 1) = deform(x).transpose();
  }
  r.mean = r.shapes.rowwise().mean();
  r.meshFiles = {(dir / "s0.vtk").string(), (dir / "s1.vtk").string()};
  ReconstructionOptions o;
  o.templateSubject = 0;
  const SurfaceReconstructor rec(r, o);
  ASSERT_TRUE(rec.available()) << rec.note();
  const TriangleMesh got = rec.shape(r.shapes.col(1));
  TriangleMesh target = ellipsoid(5);  // finer truth surface
  for (int i = 0; i < target.numVertices(); ++i) target.V.row(i) = deform(target.V.row(i));
  double worst = 0, sum = 0;
  int count = 0;
  for (int i = 0; i < got.numVertices(); i += 2, ++count) {
    const double d = distanceToSurface(got.V.row(i).transpose(), target);
    worst = std::max(worst, d);
    sum += d;
  }
  RecordProperty("max_distance_voxels", std::to_string(worst));
  RecordProperty("mean_distance_voxels", std::to_string(sum / count));
  std::printf("own-particle reconstruction: max %.4f, mean %.4f voxel (lambda %.4g)\n", worst, sum / count, rec.lambda());
  EXPECT_LT(worst, 0.5);
  // The template itself is reproduced (identity is affine).
  EXPECT_LT((rec.shape(r.shapes.col(0)).V - tmpl.V).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Reconstruction, IcosphereTemplateFollowsMeanAndModes) {
  const AnalysisResults r = reporttest::syntheticEllipsoidResults(12, 200, true);
  ReconstructionOptions o;
  const ReconstructedSurfaces s = reconstructSurfaces(r, o);
  ASSERT_TRUE(s.available) << s.note;
  // The mean surface passes within a fraction of a voxel of the mean particles.
  const PointMatrix mp = r.toPoints(r.mean);
  double worst = 0;
  for (int j = 0; j < r.particles; ++j) worst = std::max(worst, distanceToSurface(mp.row(j).transpose(), s.mean));
  EXPECT_LT(worst, 0.25);
  ASSERT_EQ(s.modes.size(), 3u * r.modeSigmas.size());
  // Linearity: the +2 sd sample is the mean plus twice the per-sd displacement array.
  for (const ModeSurface& ms : s.modes) {
    const PointMatrix& d = s.mean.pointData.at("mode" + std::to_string(ms.mode + 1) + "_displacement");
    EXPECT_LT((ms.mesh.V - s.mean.V - ms.sigma * d).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(ms.mesh.pointData.at("normal_displacement").rows(), ms.mesh.numVertices());
  }
  const std::string p = "control_vs_patient";
  for (const char* a : {"_mean_difference", "_difference_magnitude", "_normal_displacement", "_pvalue", "_pvalue_fdr",
                        "_t2", "_lda_direction"})
    ASSERT_TRUE(s.mean.pointData.count(p + a)) << p + a;
  const Eigen::MatrixXd& pv = s.mean.pointData.at(p + "_pvalue");
  EXPECT_GE(pv.minCoeff(), 0.0);
  EXPECT_LE(pv.maxCoeff(), 1.0);
  // Patients are wider in y: the difference points outward at the y poles.
  Eigen::Index top;
  s.mean.V.col(1).maxCoeff(&top);
  EXPECT_GT(s.mean.pointData.at(p + "_normal_displacement")(top, 0), 0.5);
  ASSERT_EQ(s.groups.size(), 2u);
}

TEST(Reconstruction, WritesMeshesWithArrays) {
  const AnalysisResults r = reporttest::syntheticEllipsoidResults(8, 150, true);
  ReconstructionOptions o;
  o.maxModes = 1;
  ReconstructedSurfaces s = reconstructSurfaces(r, o);
  const fs::path dir = fs::path(PSSM_BINARY_DIR) / "Testing" / "AnalyzeReport" / "reconstruction-write";
  fs::remove_all(dir);
  writeReconstructedSurfaces(s, dir.string(), o);
  ASSERT_EQ(s.files.size(), 1u + 4u + 2u);
  EXPECT_EQ(s.files[0], "meshes/mean.vtk");
  EXPECT_EQ(s.files[1], "meshes/mode1_minus2sd.vtk");
  const TriangleMesh back = readMesh((dir / "meshes" / "mean.vtk").string());
  EXPECT_EQ(back.numVertices(), s.mean.numVertices());
  ASSERT_TRUE(back.pointData.count("control_vs_patient_pvalue"));
  EXPECT_EQ(back.pointData.at("mode1_displacement").cols(), 3);
}

TEST(Reconstruction, ExplainsWhyThereAreNoSurfaces) {
  AnalysisResults r = reporttest::syntheticEllipsoidResults(6, 60, false);
  r.dims = 2;
  EXPECT_FALSE(reconstructSurfaces(r, {}).available);
  EXPECT_NE(reconstructSurfaces(r, {}).note.find("3D particles only"), std::string::npos);
  // A torus-like particle set is not star-shaped about its centroid: the sphere map folds.
  AnalysisResults t = reporttest::syntheticEllipsoidResults(6, 400, false);
  for (int s = 0; s < 6; ++s)
    for (int j = 0; j < 400; ++j) {
      const double u = 2 * M_PI * (j % 40) / 40.0, v = 2 * M_PI * (j / 40) / 10.0 + 0.01 * s;
      t.shapes.block<3, 1>(3 * j, s) << (10 + 4 * std::cos(v)) * std::cos(u), (10 + 4 * std::cos(v)) * std::sin(u),
          4 * std::sin(v);
    }
  t.mean = t.shapes.rowwise().mean();
  const ReconstructedSurfaces st = reconstructSurfaces(t, {});
  EXPECT_FALSE(st.available);
  EXPECT_NE(st.note.find("not star-shaped"), std::string::npos) << st.note;
  AnalysisResults bad = reporttest::syntheticEllipsoidResults(6, 60, false);
  bad.meshFiles = {"only-one.vtk"};
  EXPECT_THROW(reconstructSurfaces(bad, {}), InvalidArgument);
  // Meshes in another frame than the particles (e.g. groomed meshes with world particles).
  const fs::path dir = fs::path(PSSM_BINARY_DIR) / "Testing" / "AnalyzeReport" / "reconstruction-frame";
  fs::create_directories(dir);
  TriangleMesh far = ellipsoid(3);
  far.V.col(0).array() += 100.0;
  writeMesh((dir / "far.vtk").string(), far);
  AnalysisResults moved = reporttest::syntheticEllipsoidResults(6, 60, false);
  moved.meshFiles.assign(6, (dir / "far.vtk").string());
  const ReconstructedSurfaces sm = reconstructSurfaces(moved, {});
  EXPECT_FALSE(sm.available);
  EXPECT_NE(sm.note.find("different coordinate frames"), std::string::npos) << sm.note;
}

TEST(Reconstruction, GroomedMeshWithWorldParticlesUsesTheLocalParticles) {
  // The optimizer's world particles are a similarity transform of its local ones, which lie on the
  // groomed mesh: the template goes through the local file beside the world file.
  const fs::path dir = fs::path(PSSM_BINARY_DIR) / "Testing" / "AnalyzeReport" / "reconstruction-local";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const TriangleMesh groomed = ellipsoid(3);
  writeMesh((dir / "s0.vtk").string(), groomed);
  const int m = 120, stride = groomed.numVertices() / m;
  PointMatrix local(m, 3);
  for (int j = 0; j < m; ++j) local.row(j) = groomed.V.row(j * stride);
  Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(100, -40, 7);
  auto toWorld = [&](const PointMatrix& p) { return PointMatrix(((1.1 * p) * rot.transpose()).rowwise() + shift); };
  writeParticles((dir / "s0_local.particles").string(), local);
  AnalysisResults r;
  r.particles = m;
  r.particlesPerDomain = {m};
  r.shapes.resize(3 * m, 1);
  const PointMatrix world = toWorld(local);
  for (int j = 0; j < m; ++j) r.shapes.block<3, 1>(3 * j, 0) = world.row(j).transpose();
  r.mean = r.shapes.col(0);
  r.subjectNames = {"s0"};
  r.subjectFiles = {(dir / "s0_world.particles").string()};
  r.meshFiles = {(dir / "s0.vtk").string()};
  {
    const SurfaceReconstructor rec(r, {});
    ASSERT_TRUE(rec.available()) << rec.note();
    EXPECT_NE(rec.note().find("s0_local.particles"), std::string::npos) << rec.note();
    EXPECT_LT((rec.shape(r.mean).V - toWorld(groomed.V)).cwiseAbs().maxCoeff(), 1e-8);  // affine: exact
  }
  fs::remove(dir / "s0_local.particles");
  const SurfaceReconstructor none(r, {});
  EXPECT_FALSE(none.available());
  EXPECT_NE(none.note().find("different coordinate frames"), std::string::npos) << none.note();
}
