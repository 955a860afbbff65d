// Geodesic distance-to-landmark and per-vertex scalar features (issue 13): SurfaceFieldFeature on
// sphere mesh domains against the great-circle arc and finite differences (face and vertex
// gradients, log), the landmark and .fea file readers, and the set-up's label, count, snapping and
// component checks (file:line messages).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include <Eigen/Geometry>

#include "MeshShapes.h"
#include "OptimizeTestSupport.h"
#include "SurfaceFeatureSetup.h"
#include "SurfaceFeatures.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/IO/ParticleFile.h"
#include "pssm/Mesh/LandmarkDistance.h"
#include "pssm/Mesh/MeshFIM.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Particles/MeshSurfaceDomain.h"

using namespace pssm;
namespace {

constexpr double kR = 10.0;

double arc(const Vector3& a, const Vector3& b) {
  return kR * std::atan2(a.normalized().cross(b.normalized()).norm(), a.normalized().dot(b.normalized()));
}

struct SphereCase {
  ParticleSystem<3> ps{2, 1};
  std::vector<std::vector<Vector3>> landmarks;  // per domain, on the mesh
  std::vector<std::shared_ptr<const SurfaceFields>> fields;
};

// Two icosphere domains of radius kR, two point landmarks each (the second shape's rotated), six
// particles inside faces.
SphereCase sphereCase() {
  SphereCase c;
  std::vector<PositionsD<3>> pos;
  for (int s = 0; s < 2; ++s) {
    const TriangleMesh m = pssm::testing::icosphere(16, kR);
    auto dom = std::make_shared<MeshSurfaceDomain>(m, MeshDomainOptions{}, "sphere " + std::to_string(s));
    auto surf = std::make_shared<const LocatedSurface>(m);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3 * s, Vector3::UnitZ()).toRotationMatrix();
    std::vector<SurfaceLandmark> marks;
    std::vector<Vector3> at;
    for (const Vector3& d : {Vector3(0.2, 0.9, 0.3), Vector3(-0.6, 0.1, -0.7)}) {
      const SurfacePoint p = surf->closestPoint(kR * (R * d).normalized());
      marks.push_back(SurfaceLandmark{{p}, false});
      at.push_back(surfacePosition(m, p));
    }
    const MeshFIM fim(m);
    const auto d = surfaceLandmarkDistances(fim, m, marks);
    Eigen::MatrixXd v(m.numVertices(), 2);
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < m.numVertices(); ++i) v(i, k) = d[std::size_t(k)][std::size_t(i)];
    c.fields.push_back(std::make_shared<const SurfaceFields>(surf, v, std::vector<std::string>{"a", "b"}));
    c.landmarks.push_back(at);
    PositionsD<3> P(6, 3);
    for (int i = 0; i < 6; ++i) {
      const int f = 211 * i + 17 * s + 5;
      const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), cc = m.V.row(m.F(f, 2));
      P.row(i) = (0.3 * a + 0.25 * b + 0.45 * cc).transpose();
    }
    c.ps.setDomain(s, dom);
    pos.push_back(P);
  }
  c.ps.setAllLocalPositions(pos);
  return c;
}

SurfaceFieldFeature feature(const SphereCase& c, FieldGradient g, bool log, double scale = 1.0) {
  SurfaceFieldFeature::Options o;
  o.gradient = g;
  o.applyLog = log;
  o.scales = {Vector::Constant(2, scale)};
  return SurfaceFieldFeature(c.fields, o);
}

// Two directions in the domain's tangent plane at the particle (its face's axes with their
// normal components removed): the feature projects its gradient on that plane, and the field's
// value at x + h t is that at x + h t's projection onto the particle's face.
std::vector<PointD<3>> tangents(const SphereCase& c, int dom, int i) {
  const PointD<3> x = c.ps.localPosition(dom, i);
  const FaceFrame& fr = c.fields[std::size_t(dom)]->surface().frame(c.fields[std::size_t(dom)]->surface().locate(x));
  const PointD<3> n = c.ps.domain(dom).normal(x);
  return {(fr.u - n.dot(fr.u) * n).normalized(), (fr.v - n.dot(fr.v) * n).normalized()};
}

// Worst |J t - central difference| over the particles farther than `away` from both landmarks.
double worstFiniteDifference(const CorrespondenceFeature<3>& feat, SphereCase& c, double h, double away = 0) {
  double worst = 0;
  for (int dom = 0; dom < 2; ++dom)
    for (int i = 0; i < 6; ++i) {
      const Vector3 xi = c.ps.localPosition(dom, i);
      if (std::min(arc(xi, c.landmarks[std::size_t(dom)][0]), arc(xi, c.landmarks[std::size_t(dom)][1])) < away)
        continue;
      Vector f(2), fp(2), fm(2);
      Matrix J(2, 3), Jd(2, 3);
      feat.evaluate(c.ps, dom, i, f, J);
      const PointD<3> x = c.ps.localPosition(dom, i);
      for (const PointD<3>& t : tangents(c, dom, i)) {
        c.ps.setLocalPosition(dom, i, x + h * t);
        feat.evaluate(c.ps, dom, i, fp, Jd);
        c.ps.setLocalPosition(dom, i, x - h * t);
        feat.evaluate(c.ps, dom, i, fm, Jd);
        c.ps.setLocalPosition(dom, i, x);
        worst = std::max(worst, ((fp - fm) / (2 * h) - J * t).norm());
      }
    }
  return worst;
}

TEST(LandmarkFeature, ValuesAreTheGreatCircleDistancesToTheLandmarks) {
  SphereCase c = sphereCase();
  const SurfaceFieldFeature feat = feature(c, FieldGradient::Vertex, false, 0.5);
  ASSERT_EQ(feat.rows(), 2);
  const double h = c.fields[0]->surface().meanEdge();
  for (int dom = 0; dom < 2; ++dom)
    for (int i = 0; i < 6; ++i) {
      Vector f(2);
      Matrix J(2, 3);
      feat.evaluate(c.ps, dom, i, f, J);
      const Vector3 x = c.ps.localPosition(dom, i);
      for (int k = 0; k < 2; ++k) {
        const double exact = arc(x, c.landmarks[std::size_t(dom)][std::size_t(k)]);
        // the FIM error (~0.5%) plus the linear interpolation of the cone near a landmark
        EXPECT_NEAR(f[k] / 0.5, exact, 0.005 * exact + 0.05 * h) << dom << " " << i << " " << k;
      }
      EXPECT_LT((J * c.ps.domain(dom).normal(x)).norm(), 1e-12);  // tangent: no normal component
    }
}

TEST(LandmarkFeature, FaceJacobianMatchesFiniteDifferencesExactly) {
  SphereCase c = sphereCase();
  const SurfaceFieldFeature face = feature(c, FieldGradient::Face, false, 2.0);
  EXPECT_LT(worstFiniteDifference(face, c, 1e-5), 1e-6);
  const SurfaceFieldFeature logFace = feature(c, FieldGradient::Face, true);
  EXPECT_LT(worstFiniteDifference(logFace, c, 1e-5), 1e-6);
}

TEST(LandmarkFeature, VertexJacobianAgreesWithTheFaceJacobianToTheMeshResolution) {
  SphereCase c = sphereCase();
  const SurfaceFieldFeature vtx = feature(c, FieldGradient::Vertex, false);
  // the vertex gradient is a smoothed derivative: against finite differences within a face it
  // differs by O(h |Hessian|); unit-speed distances make that a few percent at this resolution
  const double err = worstFiniteDifference(vtx, c, 1e-5, 3 * c.fields[0]->surface().meanEdge());
  std::cout << "[measure] vertex Jacobian vs finite differences within a face: max " << err << "\n";
  EXPECT_LT(err, 0.1);
  EXPECT_GT(err, 1e-9);  // it is not the face gradient
}

TEST(LandmarkFeature, LogFeatureIsLogOfDistancePlusMeanEdge) {
  SphereCase c = sphereCase();
  const SurfaceFieldFeature lin = feature(c, FieldGradient::Vertex, false), lg = feature(c, FieldGradient::Vertex, true);
  const double h = c.fields[0]->surface().meanEdge();
  Vector f(2), g(2);
  Matrix J(2, 3), K(2, 3);
  lin.evaluate(c.ps, 0, 3, f, J);
  lg.evaluate(c.ps, 0, 3, g, K);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(g[k], std::log(f[k] + h), 1e-12);
    EXPECT_LT((K.row(k) - J.row(k) / (f[k] + h)).norm(), 1e-12);
  }
}

// ---- files ---------------------------------------------------------------------------------

std::string writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(LandmarkFiles, CsvAndParticleFormats) {
  const std::string dir = test::freshDirectory("lm-files");
  const auto csv = readLandmarkFile(writeText(dir + "/a.csv", "# slots\nx,label,y,z,note\n1,ridge,2,3,n\n\n4,s1,5,6,\n7,s1,8,9,x\n"));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[0].label, "ridge");
  EXPECT_EQ(csv[0].line, 3);
  EXPECT_EQ(csv[2].label, "s1");
  EXPECT_EQ(csv[2].x, Vector3(7, 8, 9));
  EXPECT_EQ(csv[2].line, 6);
  const auto pts = readLandmarkFile(writeText(dir + "/a.particles", "1 2 3\n\n4 5 6\n"));
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1].label, "1");
  EXPECT_EQ(pts[1].line, 3);
  EXPECT_EQ(readLandmarkFile(dir + "/a.particles", {"c", "c"})[1].label, "c");
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const ParseError& e) {
      return e.issues().front().format();
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { readLandmarkFile(writeText(dir + "/n.particles", "1 2 3\n1 nan 3\n")); }),
            dir + "/n.particles:2: non-finite coordinate 'nan'");
  EXPECT_EQ(message([&] { readLandmarkFile(writeText(dir + "/h.csv", "name,x,y,z\n")); }),
            dir + "/h.csv:1: the header has no column 'label' (a landmark CSV needs label, x, y, z)");
  EXPECT_EQ(message([&] { readLandmarkFile(writeText(dir + "/e.csv", "label,x,y,z\n,1,2,3\n")); }),
            dir + "/e.csv:2: empty landmark label");
  EXPECT_EQ(message([&] { readLandmarkFile(dir + "/a.particles", {"only"}); }),
            dir + "/a.particles:3: 2 landmark points but <landmark_labels> has 1 labels (one per point)");
}

void writeFea(const std::string& path, const std::vector<float>& v, int extraBytes = 0) {
  std::ofstream o(path, std::ios::binary);
  const std::uint32_t n = std::uint32_t(v.size());
  o.write(reinterpret_cast<const char*>(&n), 4);
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(4 * v.size()));
  for (int i = 0; i < extraBytes; ++i) o.put('\0');
}

TEST(LandmarkFiles, FeaFiles) {
  const std::string dir = test::freshDirectory("fea-files");
  writeFea(dir + "/a.fea", {1.5f, -2.0f, 3.25f});
  EXPECT_EQ(readFeatureFile(dir + "/a.fea"), (std::vector<double>{1.5, -2.0, 3.25}));
  writeFea(dir + "/b.fea", {1.0f}, 2);
  try {
    readFeatureFile(dir + "/b.fea");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.issues().front().format(), dir + "/b.fea: feature file of 10 bytes; its count 1 needs 8 (uint32 "
                                                 "count, then one float32 per vertex)");
  }
  writeFea(dir + "/c.fea", {1.0f, std::nanf("")});
  EXPECT_THROW(readFeatureFile(dir + "/c.fea"), ParseError);
}

// ---- the set-up's checks --------------------------------------------------------------------

struct SetupCase {
  std::string dir;
  OptimizeSettings s;
  std::unique_ptr<ParticleSystem<3>> ps;
};

// Three sphere meshes (radius kR) with point landmarks from `files` (name -> contents).
SetupCase setupCase(const std::string& name, const std::vector<std::string>& contents, const std::string& ext) {
  SetupCase c;
  c.dir = test::freshDirectory(name);
  c.ps = std::make_unique<ParticleSystem<3>>(int(contents.size()), 1);
  for (std::size_t k = 0; k < contents.size(); ++k) {
    const std::string mesh = c.dir + "/s" + std::to_string(k) + ".ply";
    writeMesh(mesh, pssm::testing::icosphere(8, kR));
    c.s.inputs.push_back(mesh);
    c.s.surfaceFeatures.landmarkFiles.push_back(writeText(c.dir + "/s" + std::to_string(k) + ext, contents[k]));
    c.ps->setDomain(int(k), std::make_shared<MeshSurfaceDomain>(mesh));
  }
  c.s.domainsPerShape = 1;
  c.s.domainType = "mesh";
  c.s.schedule.numberOfParticles = {64};
  c.s.surfaceFeatures.landmarks = true;
  return c;
}

std::string setupError(SetupCase& c) {
  try {
    detail::surfaceFeatures<3>(c.s, *c.ps, 1.0);
  } catch (const ParseError& e) {
    std::string m;
    for (const auto& i : e.issues()) m += i.format() + "\n";
    return m;
  }
  return "no error";
}

TEST(LandmarkSetup, BuildsOneFieldPerLabelInTheFirstShapesOrder) {
  SetupCase c = setupCase("lm-ok", {"label,x,y,z\ntip,0,0,10\nrim,10,0,0\nrim,0,10,0\n",
                                    "label,x,y,z\nrim,0,-10,0\ntip,0,0,-10\n"}, ".csv");
  std::vector<detail::SurfaceFeatureDomainInfo> info;
  const auto list = detail::surfaceFeatures<3>(c.s, *c.ps, 1.0, &info);
  ASSERT_EQ(list.size(), 1u);
  const auto& f = dynamic_cast<const SurfaceFieldFeature&>(*list[0]);
  ASSERT_EQ(f.rows(), 2);
  EXPECT_EQ(f.fields(1).names(), (std::vector<std::string>{"tip", "rim"}));
  EXPECT_EQ(info[0].landmarks, 2);
  EXPECT_EQ(info[0].landmarkPoints, 3);
  EXPECT_LT(info[0].maxSnap, 0.1);
  // shape 1: 'tip' at the south pole, so the north pole is half a great circle away
  const Vector v = f.values(1, Vector3(0, 0, kR));
  EXPECT_NEAR(v[0], M_PI * kR, 0.02 * M_PI * kR);
  // shape 0: 'rim' is the point set {+x, +y}: distance from -x is to the nearer, a quarter circle
  EXPECT_NEAR(f.values(0, Vector3(0, -kR, 0))[1], 0.5 * M_PI * kR, 0.02 * M_PI * kR);
}

TEST(LandmarkSetup, PolylineCurvesAreTheDistanceToTheJoinedPoints) {
  // a quarter of the equator as three points: as a point set the distance from its middle is to
  // the nearest point; as a polyline to the curve through them (0 at the equator between them)
  SetupCase c = setupCase("lm-curve", {"label,x,y,z\nc,10,0,0\nc,7.0710678,7.0710678,0\nc,0,10,0\n",
                                       "label,x,y,z\nc,10,0,0\nc,7.0710678,7.0710678,0\nc,0,10,0\n"}, ".csv");
  const Vector3 between = kR * Vector3(std::cos(M_PI / 8), std::sin(M_PI / 8), 0);
  const auto points = detail::surfaceFeatures<3>(c.s, *c.ps, 1.0);
  const double dPoints = dynamic_cast<const SurfaceFieldFeature&>(*points[0]).values(0, between)[0];
  c.s.surfaceFeatures.polylines = true;
  const auto line = detail::surfaceFeatures<3>(c.s, *c.ps, 1.0);
  const double dLine = dynamic_cast<const SurfaceFieldFeature&>(*line[0]).values(0, between)[0];
  EXPECT_NEAR(dPoints, kR * M_PI / 8, 0.1 * kR * M_PI / 8);
  // within a mean edge of 0 (the planar front from a curve on this coarse mesh), not a sixteenth
  // of a great circle
  const double h = dynamic_cast<const SurfaceFieldFeature&>(*line[0]).fields(0).surface().meanEdge();
  EXPECT_LT(dLine, h);
  EXPECT_LT(dLine, 0.25 * dPoints);
}

TEST(LandmarkSetup, UnknownAndMissingLabelsNameFileAndLine) {
  SetupCase c = setupCase("lm-labels", {"label,x,y,z\ntip,0,0,10\nrim,10,0,0\n", "label,x,y,z\ntip,0,0,10\nrom,10,0,0\n"},
                          ".csv");
  EXPECT_EQ(setupError(c), c.dir + "/s1.csv:3: landmark label 'rom' is not one of the first shape's (" + c.dir +
                               "/s0.csv: tip, rim)\n" + c.dir + "/s1.csv: no landmark 'rim' (" + c.dir +
                               "/s0.csv has it on line 3)\n");
}

TEST(LandmarkSetup, WrongCountsOfUnlabelledLandmarks) {
  SetupCase c = setupCase("lm-count", {"0 0 10\n10 0 0\n", "0 0 10\n"}, ".particles");
  EXPECT_EQ(setupError(c), c.dir + "/s1.particles:1: 1 landmarks but " + c.dir +
                               "/s0.particles (the first shape's) has 2\n");
}

TEST(LandmarkSetup, LandmarkFartherThanTheSnapToleranceIsRefused) {
  SetupCase c = setupCase("lm-snap", {"0 0 10\n0 0 13\n", "0 0 10\n10 0 0\n"}, ".particles");
  c.s.surfaceFeatures.snapTolerance = 1.0;
  EXPECT_EQ(setupError(c), c.dir + "/s0.particles:2: landmark '1' is 3 from the surface of " + c.dir +
                               "/s0.ply, more than the snap tolerance 1 (<landmark_snap_tolerance>)\n");
}

TEST(LandmarkSetup, LandmarkOnAnotherComponentIsRefused) {
  SetupCase c = setupCase("lm-comp", {"0 0 10\n", "0 0 10\n"}, ".particles");
  // shape 1's feature surface: its sphere plus a small far one, the landmark on the small one
  TriangleMesh big = pssm::testing::icosphere(8, kR), small = pssm::testing::icosphere(2, 1.0);
  TriangleMesh m;
  m.V.resize(big.numVertices() + small.numVertices(), 3);
  m.V << big.V, small.V.rowwise() + Eigen::RowVector3d(0, 0, 30);
  m.F.resize(big.numFaces() + small.numFaces(), 3);
  m.F << big.F, small.F.array() + big.numVertices();
  writeMesh(c.dir + "/two.ply", m);
  c.s.surfaceFeatures.meshFiles = {c.s.inputs[0], c.dir + "/two.ply"};
  writeText(c.s.surfaceFeatures.landmarkFiles[1], "0 0 31\n");
  EXPECT_EQ(setupError(c), c.dir + "/s1.particles:1: landmark '0' lies on another component of the surface of " +
                               c.dir + "/s1.ply (component of " + std::to_string(small.numFaces()) +
                               " faces; the particles live on the largest, of " + std::to_string(big.numFaces()) +
                               " faces)\n");
}

TEST(LandmarkSetup, FeaAttributesAreReadPerVertex) {
  SetupCase c = setupCase("fea-ok", {"0 0 10\n", "0 0 10\n"}, ".particles");
  c.s.surfaceFeatures.landmarks = false;
  c.s.meshBasedAttributes = true;
  c.s.attributesPerDomain = {1};
  c.s.attributeScales = {3.0};
  const int nv = pssm::testing::icosphere(8, kR).numVertices();
  for (int k = 0; k < 2; ++k) {
    std::vector<float> v(static_cast<std::size_t>(nv));
    const TriangleMesh m = pssm::testing::icosphere(8, kR);
    for (int i = 0; i < nv; ++i) v[std::size_t(i)] = float(m.V(i, 2) + k);  // height (+ k)
    writeFea(c.dir + "/s" + std::to_string(k) + ".fea", v);
    c.s.surfaceFeatures.attributeFiles.push_back(c.dir + "/s" + std::to_string(k) + ".fea");
  }
  const auto list = detail::surfaceFeatures<3>(c.s, *c.ps, 1.0);
  ASSERT_EQ(list.size(), 1u);
  const auto& f = dynamic_cast<const SurfaceFieldFeature&>(*list[0]);
  EXPECT_NEAR(f.values(1, Vector3(kR, 0, 0))[0], 1.0, 1e-5);
  EXPECT_NEAR(f.values(0, Vector3(0, 0, kR))[0], kR, 1e-5);
  writeFea(c.dir + "/s1.fea", {1.0f, 2.0f});
  try {
    detail::surfaceFeatures<3>(c.s, *c.ps, 1.0);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.issues().front().format(), c.dir + "/s1.fea: 2 values but the mesh of " + c.dir + "/s1.ply has " +
                                               std::to_string(nv) + " vertices");
  }
}

}  // namespace
