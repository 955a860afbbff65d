// LocatedSurface and SurfaceFields (issue 13): the interpolated geodesic distance to a landmark
// on a sphere against the great-circle arc, its gradient against the analytic one, the face
// gradient against finite differences, the continuity of the vertex gradient across edges
// (the face gradient jumps), curve landmarks, components.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Geometry>

#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/LandmarkDistance.h"
#include "pssm/Mesh/MeshFIM.h"
#include "pssm/Mesh/SurfaceFields.h"

namespace pssm {
namespace {

constexpr double kR = 10.0;

// Great-circle distance on the sphere of radius kR between the directions of a and b.
double arc(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return kR * std::atan2(a.normalized().cross(b.normalized()).norm(), a.normalized().dot(b.normalized()));
}
// Its surface gradient at x (unit tangent pointing away from the landmark p).
Eigen::Vector3d arcGradient(const Eigen::Vector3d& x, const Eigen::Vector3d& p) {
  const Eigen::Vector3d n = x.normalized();
  const Eigen::Vector3d t = p.normalized() - n.dot(p.normalized()) * n;
  return -t.normalized();
}

std::vector<Eigen::Vector3d> randomDirections(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) out.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  return out;
}

struct SphereField {
  std::shared_ptr<const LocatedSurface> surface;
  std::shared_ptr<const SurfaceFields> fields;
  Eigen::Vector3d landmark;  // on the mesh
};

SphereField sphereField(int n, const Eigen::Vector3d& direction) {
  SphereField s;
  s.surface = std::make_shared<const LocatedSurface>(testing::icosphere(n, kR));
  double snap = 0;
  const SurfacePoint p = s.surface->closestPoint(direction.normalized() * kR, &snap);
  s.landmark = surfacePosition(s.surface->mesh(), p);
  const MeshFIM fim(s.surface->mesh());
  SurfaceLandmark lm;
  lm.points = {p};
  const auto d = surfaceLandmarkDistances(fim, s.surface->mesh(), {lm});
  Eigen::MatrixXd v(s.surface->numVertices(), 1);
  for (int i = 0; i < s.surface->numVertices(); ++i) v(i, 0) = d[0][std::size_t(i)];
  s.fields = std::make_shared<const SurfaceFields>(s.surface, v, std::vector<std::string>{"L"});
  return s;
}

TEST(SurfaceFields, InterpolatedLandmarkDistanceMatchesGreatCircleArc) {
  const SphereField s = sphereField(24, {0.3, 0.8, -0.2});
  double sum = 0, worst = 0;
  int n = 0;
  Eigen::VectorXd f(1);
  Eigen::MatrixXd G(1, 3);
  for (const auto& u : randomDirections(400, 7)) {
    const double exact = arc(u, s.landmark);
    if (exact < 0.1 * kR || exact > 0.9 * M_PI * kR) continue;  // away from the source and its antipode
    s.fields->evaluate(u * kR, FieldGradient::Vertex, f, G);
    const double rel = std::abs(f[0] - exact) / exact;
    sum += rel;
    worst = std::max(worst, rel);
    ++n;
  }
  std::cout << "[measure] sphere n=24 (" << s.surface->numVertices() << " vertices): distance rel. error mean "
            << sum / n << ", max " << worst << "\n";
  EXPECT_LT(sum / n, 0.005);
  EXPECT_LT(worst, 0.02);
}

TEST(SurfaceFields, VertexGradientIsTheGreatCircleDirection) {
  const SphereField s = sphereField(24, {0.3, 0.8, -0.2});
  double sumAngle = 0, worst = 0, sumNormal = 0;
  int n = 0;
  Eigen::VectorXd f(1);
  Eigen::MatrixXd G(1, 3);
  for (const auto& u : randomDirections(400, 11)) {
    const double exact = arc(u, s.landmark);
    if (exact < 0.15 * kR || exact > 0.85 * M_PI * kR) continue;
    s.fields->evaluate(u * kR, FieldGradient::Vertex, f, G);
    const Eigen::Vector3d g = G.row(0).transpose(), a = arcGradient(u, s.landmark);
    const double angle = std::acos(std::clamp(g.normalized().dot(a), -1.0, 1.0));
    sumAngle += angle;
    worst = std::max(worst, angle);
    sumNormal += std::abs(g.norm() - 1.0);
    ++n;
  }
  std::cout << "[measure] vertex gradient vs analytic: angle mean " << sumAngle / n * 180 / M_PI << " deg, max "
            << worst * 180 / M_PI << " deg; | |g| - 1 | mean " << sumNormal / n << "\n";
  EXPECT_LT(sumAngle / n, 1.0 * M_PI / 180);
  EXPECT_LT(worst, 4.0 * M_PI / 180);
  EXPECT_LT(sumNormal / n, 0.02);
}

TEST(SurfaceFields, FaceGradientIsTheExactDerivativeOfTheInterpolant) {
  const SphereField s = sphereField(16, {0.0, 0.0, 1.0});
  const LocatedSurface& S = *s.surface;
  Eigen::VectorXd f(1), fp(1), fm(1);
  Eigen::MatrixXd G(1, 3), Gx(1, 3);
  int checked = 0;
  for (int face = 0; face < S.numFaces(); face += 37) {
    const FaceFrame& fr = S.frame(face);
    const Eigen::Vector3d c = fr.origin + fr.lift((fr.q1 + fr.q2) / 3.0);  // centroid
    s.fields->evaluate(c, face, FieldGradient::Face, f, G);
    for (const Eigen::Vector3d& t : {fr.u, fr.v}) {
      const double eps = 1e-4 * S.meanEdge();
      s.fields->evaluate(c + eps * t, face, FieldGradient::Face, fp, Gx);
      s.fields->evaluate(c - eps * t, face, FieldGradient::Face, fm, Gx);
      EXPECT_NEAR((fp[0] - fm[0]) / (2 * eps), G.row(0).dot(t), 1e-7);
      ++checked;
    }
    EXPECT_NEAR(G.row(0).dot(fr.normal()), 0.0, 1e-12);  // in the face plane
  }
  EXPECT_GT(checked, 50);
}

TEST(SurfaceFields, VertexGradientMatchesFiniteDifferencesOverAFewEdges) {
  const SphereField s = sphereField(24, {0.3, 0.8, -0.2});
  const LocatedSurface& S = *s.surface;
  Eigen::VectorXd f(1), fp(1), fm(1);
  Eigen::MatrixXd G(1, 3), Gx(1, 3);
  double worst = 0;
  int n = 0;
  for (const auto& u : randomDirections(200, 3)) {
    const double exact = arc(u, s.landmark);
    if (exact < 0.2 * kR || exact > 0.8 * M_PI * kR) continue;
    const Eigen::Vector3d x = u * kR;
    s.fields->evaluate(x, FieldGradient::Vertex, f, G);
    // tangent directions; steps of 2 mean edges along the sphere (great circles)
    const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
    for (const Eigen::Vector3d& t : {t1, t2}) {
      const double h = 2 * S.meanEdge(), a = h / kR;
      const Eigen::Vector3d xp = kR * (std::cos(a) * u + std::sin(a) * t), xm = kR * (std::cos(a) * u - std::sin(a) * t);
      s.fields->evaluate(xp, FieldGradient::Vertex, fp, Gx);
      s.fields->evaluate(xm, FieldGradient::Vertex, fm, Gx);
      worst = std::max(worst, std::abs((fp[0] - fm[0]) / (2 * h) - G.row(0).dot(t)));
      ++n;
    }
  }
  std::cout << "[measure] vertex gradient vs central differences over 2 edges: max |error| " << worst << "\n";
  EXPECT_GT(n, 100);
  EXPECT_LT(worst, 0.03);
}

TEST(SurfaceFields, VertexGradientIsContinuousAcrossEdgesFaceGradientIsNot) {
  const SphereField s = sphereField(16, {0.3, 0.8, -0.2});
  const LocatedSurface& S = *s.surface;
  const TriangleMesh& m = S.mesh();
  Eigen::VectorXd f(1);
  Eigen::MatrixXd Ga(1, 3), Gb(1, 3);
  double faceJump = 0, vertexJump = 0;
  int edges = 0;
  // for face pairs sharing an edge: the edge midpoint evaluated on either face
  for (int fa = 0; fa < S.numFaces(); fa += 5) {
    for (int fb = fa + 1; fb < std::min(S.numFaces(), fa + 400); ++fb) {
      int shared[2], k = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (m.F(fa, i) == m.F(fb, j) && k < 2) shared[k++] = m.F(fa, i);
      if (k != 2) continue;
      const Eigen::Vector3d mid = 0.5 * (m.V.row(shared[0]) + m.V.row(shared[1])).transpose();
      if (arc(mid, s.landmark) < 0.15 * kR || arc(mid, s.landmark) > 0.85 * M_PI * kR) continue;
      s.fields->evaluate(mid, fa, FieldGradient::Face, f, Ga);
      s.fields->evaluate(mid, fb, FieldGradient::Face, f, Gb);
      faceJump += (Ga - Gb).norm();
      s.fields->evaluate(mid, fa, FieldGradient::Vertex, f, Ga);
      s.fields->evaluate(mid, fb, FieldGradient::Vertex, f, Gb);
      vertexJump = std::max(vertexJump, (Ga - Gb).norm());
      ++edges;
    }
  }
  std::cout << "[measure] gradient jump across " << edges << " edges: face gradient mean " << faceJump / edges
            << ", vertex gradient max " << vertexJump << "\n";
  ASSERT_GT(edges, 100);
  EXPECT_LT(vertexJump, 1e-12);           // continuous: the same interpolant from both sides
  EXPECT_GT(faceJump / edges, 1e-3);      // piecewise constant: it jumps
}

TEST(SurfaceFields, PointSetAndPolylineCurveLandmarksGiveTheDistanceToTheCurve) {
  // the equator as a landmark curve: d = R |asin(z / R)|
  auto surface = std::make_shared<const LocatedSurface>(testing::icosphere(20, kR));
  const MeshFIM fim(surface->mesh());
  SurfaceLandmark set, line;
  line.polyline = true;
  for (int k = 0; k <= 48; ++k) {
    const double phi = 2 * M_PI * k / 48;
    const SurfacePoint p = surface->closestPoint(kR * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0));
    set.points.push_back(p);
    line.points.push_back(p);
  }
  const auto d = surfaceLandmarkDistances(fim, surface->mesh(), {set, line});
  for (int which = 0; which < 2; ++which) {
    double sum = 0;
    int n = 0;
    for (int v = 0; v < surface->numVertices(); ++v) {
      const double z = surface->mesh().V(v, 2);
      const double exact = kR * std::abs(std::asin(std::clamp(z / kR, -1.0, 1.0)));
      if (exact < 0.1 * kR) continue;
      sum += std::abs(d[std::size_t(which)][std::size_t(v)] - exact) / exact;
      ++n;
    }
    std::cout << "[measure] equator " << (which ? "polyline" : "point set") << ": rel. error mean " << sum / n << "\n";
    EXPECT_LT(sum / n, which ? 0.01 : 0.02);
  }
}

TEST(LocatedSurface, ComponentsAreOrderedBySize) {
  TriangleMesh a = testing::icosphere(6, 1.0), b = testing::icosphere(3, 1.0);
  TriangleMesh m;
  m.V.resize(a.numVertices() + b.numVertices(), 3);
  m.V << b.V, a.V.rowwise() + Eigen::RowVector3d(5, 0, 0);
  m.F.resize(a.numFaces() + b.numFaces(), 3);
  m.F << b.F, a.F.array() + b.numVertices();
  const LocatedSurface s(m);
  ASSERT_EQ(s.numComponents(), 2);
  EXPECT_EQ(s.componentFaces(0), a.numFaces());
  EXPECT_EQ(s.componentOfFace(0), 1);  // the small sphere comes first in the file
  EXPECT_EQ(s.componentOfFace(b.numFaces()), 0);
  EXPECT_EQ(s.locate(Eigen::Vector3d(5, 0, 1.2)) >= b.numFaces(), true);
  EXPECT_EQ(s.locate(Eigen::Vector3d(NAN, 0, 0)), -1);
  EXPECT_THROW(LocatedSurface(TriangleMesh{}), InvalidArgument);
}

TEST(SurfaceFields, RejectsNonFiniteValuesAndWrongSizes) {
  auto surface = std::make_shared<const LocatedSurface>(testing::icosphere(4, 1.0));
  Eigen::MatrixXd v = Eigen::MatrixXd::Ones(surface->numVertices(), 1);
  v(3, 0) = NAN;
  try {
    SurfaceFields(surface, v, {"depth"});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "surface field 'depth': vertex 3 has a value that is not a finite number");
  }
  EXPECT_THROW(SurfaceFields(surface, Eigen::MatrixXd::Ones(5, 1), {"x"}), InvalidArgument);
  EXPECT_THROW(SurfaceFields(surface, Eigen::MatrixXd::Ones(surface->numVertices(), 2), {"x"}), InvalidArgument);
}

}  // namespace
}  // namespace pssm
