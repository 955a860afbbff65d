#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>

#include <Eigen/Geometry>

#include "MeshShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/GeodesicTable.h"
#include "pssm/Mesh/SurfaceDistance.h"

namespace pssm {
namespace {

TEST(GeodesicTable, FixedPointRoundTrip) {
  const double dmax = 0.37;
  const GeodesicTable t = GeodesicTable::fromRows({{}, {{0, 0.1}}}, dmax);
  uint64_t rng = 1;
  double worst = 0;
  for (int i = 0; i < 100000; ++i) {
    const double d = dmax * testing::uniform01(rng);
    worst = std::max(worst, std::abs(t.decode(t.encode(d)) - d));
  }
  EXPECT_LE(worst, dmax / 131070 * (1 + 1e-12));
  EXPECT_GT(worst, 0.9 * dmax / 131070);  // the bound is attained: 16-bit resolution, not more
  EXPECT_EQ(t.encode(0), 0);
  EXPECT_EQ(t.encode(dmax), 65535);
  EXPECT_DOUBLE_EQ(t.decode(65535), dmax);
}

TEST(GeodesicTable, LargeColumnJumpsUseTheEscape) {
  const int n = 200000;
  std::vector<std::vector<std::pair<int, double>>> rows(n);
  rows[n - 1] = {{0, 0.5}, {n - 2, 0.25}, {100000, 1.0}};
  rows[70000] = {{1, 0.75}};
  const GeodesicTable t = GeodesicTable::fromRows(rows, 1.0);
  EXPECT_EQ(t.numStoredPairs(), 4u);
  EXPECT_NEAR(t.distance(n - 1, 0), 0.5, 1e-5);
  EXPECT_NEAR(t.distance(0, n - 1), 0.5, 1e-5);
  EXPECT_NEAR(t.distance(n - 2, n - 1), 0.25, 1e-5);
  EXPECT_NEAR(t.distance(100000, n - 1), 1.0, 1e-5);
  EXPECT_NEAR(t.distance(1, 70000), 0.75, 1e-5);
  EXPECT_TRUE(std::isinf(t.distance(2, 70000)));
  EXPECT_TRUE(std::isinf(t.distance(n - 1, 1)));
  EXPECT_EQ(t.distance(5, 5), 0.0);
  std::vector<int> cols;
  t.forEachInRow(n - 1, [&](int j, double) { cols.push_back(j); });
  EXPECT_EQ(cols, (std::vector<int>{n - 2, 100000, 0}));
  try {
    GeodesicTable::fromRows({{}, {{1, 0.1}}}, 1.0);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "geodesic table: row 1 holds column 1 (columns must be in [0, row))");
  }
  EXPECT_THROW(t.distance(-1, 0), InvalidArgument);
}

class SmallSphereTable : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    mesh_ = new TriangleMesh(testing::icosphere(12));  // 1442 vertices
    fim_ = new MeshFIM(*mesh_);
    dmax_ = 6 * fim_->meanEdgeLength();
    table_ = new GeodesicTable(GeodesicTable::build(*fim_, dmax_));
  }
  static void TearDownTestSuite() {
    delete table_;
    delete fim_;
    delete mesh_;
  }
  static TriangleMesh* mesh_;
  static MeshFIM* fim_;
  static GeodesicTable* table_;
  static double dmax_;
};
TriangleMesh* SmallSphereTable::mesh_ = nullptr;
MeshFIM* SmallSphereTable::fim_ = nullptr;
GeodesicTable* SmallSphereTable::table_ = nullptr;
double SmallSphereTable::dmax_ = 0;

TEST_F(SmallSphereTable, SymmetricCompleteAndEqualToDenseReference) {
  const int n = mesh_->numVertices();
  ASSERT_EQ(table_->numVertices(), n);
  const double q = dmax_ / 131070 * (1 + 1e-9);
  size_t expectedPairs = 0;
  for (int i = 0; i < n; ++i) {
    // dense reference: the full field from source i gives row i (j < i)
    const auto full = fim_->solve(GeodesicSources::vertex(i));
    for (int j = 0; j < n; ++j) {
      const double d = table_->distance(i, j);
      EXPECT_EQ(d, table_->distance(j, i));  // one stored value per pair
      if (j >= i) continue;
      if (full[j] <= dmax_) {
        ++expectedPairs;
        EXPECT_NEAR(d, full[j], q) << i << "," << j;
      } else {
        EXPECT_TRUE(std::isinf(d)) << i << "," << j;
      }
      EXPECT_TRUE(std::isinf(d) || d <= dmax_);
    }
  }
  EXPECT_EQ(table_->numStoredPairs(), expectedPairs);
  // completeness against the analytic distance: every pair within 0.9 d_max is present
  for (int i = 0; i < n; i += 7)
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d a = mesh_->V.row(i).transpose(), b = mesh_->V.row(j).transpose();
      const double exact = std::atan2(a.cross(b).norm(), a.dot(b));
      if (exact <= 0.9 * dmax_) { EXPECT_TRUE(std::isfinite(table_->distance(i, j))) << i << "," << j; }
    }
}

TEST_F(SmallSphereTable, RowsSortedAndMemoryAsComputed) {
  size_t pairs = 0, words = 0;
  for (int i = 0; i < table_->numVertices(); ++i) {
    int prev = i;
    table_->forEachInRow(i, [&](int j, double) {
      EXPECT_LT(j, prev);
      words += (prev - j) < 0xFFFF ? 2 : 4;
      prev = j;
      ++pairs;
    });
  }
  EXPECT_EQ(pairs, table_->numStoredPairs());
  EXPECT_EQ(table_->memoryBytes(), 2 * words + 8 * (table_->numVertices() + 1));
  EXPECT_LE(table_->bytesPerPair(), 6.0);
  // K ~ 3.6 (d/h)^2 full-row entries per vertex, half of it in the lower triangle
  const double perVertex = double(pairs) / table_->numVertices();
  EXPECT_GT(perVertex, 0.5 * 3.6 * 36 * 0.8);
  EXPECT_LT(perVertex, 0.5 * 3.6 * 36 * 1.25);
}

TEST_F(SmallSphereTable, DeterministicForAnyThreadCount) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const GeodesicTable one = GeodesicTable::build(*fim_, dmax_);
  omp_set_num_threads(3);
  const GeodesicTable three = GeodesicTable::build(*fim_, dmax_);
  omp_set_num_threads(before);
  ASSERT_EQ(one.numStoredPairs(), three.numStoredPairs());
  ASSERT_EQ(one.memoryBytes(), three.memoryBytes());
  for (int i = 0; i < one.numVertices(); ++i) {
    std::vector<std::pair<int, double>> a, b;
    one.forEachInRow(i, [&](int j, double d) { a.emplace_back(j, d); });
    three.forEachInRow(i, [&](int j, double d) { b.emplace_back(j, d); });
    ASSERT_EQ(a, b) << i;
  }
}

// Solver statuses are kept: a sweep cap too small to converge is reported by the table and by
// the batch solve; the default options converge everywhere.
TEST_F(SmallSphereTable, ConvergenceStatusIsReported) {
  EXPECT_TRUE(table_->converged());
  EXPECT_EQ(table_->unconvergedRows(), 0);
  FimOptions capped;
  capped.maxSweeps = 1;
  const GeodesicTable t = GeodesicTable::build(*fim_, dmax_, capped);
  EXPECT_FALSE(t.converged());
  EXPECT_EQ(t.unconvergedRows(), fim_->numVertices());  // one sweep never reaches 6 edges out
  std::vector<FimStatistics> stats;
  fim_->solveBatch({GeodesicSources::vertex(0), GeodesicSources::vertex(7)}, capped, &stats);
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_FALSE(stats[0].converged);
  EXPECT_EQ(stats[1].sweeps, 1);
  fim_->solveBatch({GeodesicSources::vertex(0)}, {}, &stats);
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_TRUE(stats[0].converged);
  EXPECT_GT(stats[0].sweeps, 1);
}

TEST_F(SmallSphereTable, PointToPointSchemes) {
  const SurfaceDistance sd(*mesh_, *table_);
  const double h = fim_->meanEdgeLength();
  uint64_t rng = 77;
  auto randomPoint = [&](int f) {
    double a = testing::uniform01(rng), b = testing::uniform01(rng);
    if (a + b > 1) { a = 1 - a; b = 1 - b; }
    SurfacePoint p;
    p.face = f;
    p.bary = Eigen::Vector3d(1 - a - b, a, b);
    return p;
  };
  // same face: Euclidean, both schemes
  const SurfacePoint x0 = randomPoint(10), y0 = randomPoint(10);
  const double e0 = (surfacePosition(*mesh_, x0) - surfacePosition(*mesh_, y0)).norm();
  EXPECT_DOUBLE_EQ(sd(x0, y0, PointDistanceScheme::TwoLayerBarycentric), e0);
  EXPECT_DOUBLE_EQ(sd(x0, y0, PointDistanceScheme::Trilateration), e0);
  // random pairs in [2, 4.5) h: both finite; trilateration beats the two layers, which
  // overestimate. (On this coarse sphere trilateration's error is curvature-dominated: it works
  // in a face's plane, ~ (d/R)^2 / 24.)
  double sumTwo = 0, sumTri = 0, signedTwo = 0;
  int count = 0, tries = 0;
  while (count < 300 && tries < 200000) {
    ++tries;
    const SurfacePoint x = randomPoint(static_cast<int>(testing::uniform01(rng) * mesh_->numFaces()));
    const SurfacePoint y = randomPoint(static_cast<int>(testing::uniform01(rng) * mesh_->numFaces()));
    const Eigen::Vector3d px = surfacePosition(*mesh_, x).normalized(), py = surfacePosition(*mesh_, y).normalized();
    const double exact = std::atan2(px.cross(py).norm(), px.dot(py));
    if (exact < 2 * h || exact >= 4.5 * h) continue;
    const double two = sd(x, y, PointDistanceScheme::TwoLayerBarycentric);
    const double tri = sd(x, y, PointDistanceScheme::Trilateration);
    ASSERT_TRUE(std::isfinite(two) && std::isfinite(tri));
    sumTwo += std::abs(two - exact) / exact;
    signedTwo += (two - exact) / exact;
    sumTri += std::abs(tri - exact) / exact;
    ++count;
  }
  ASSERT_EQ(count, 300);
  EXPECT_LT(sumTri / count, 0.007);
  EXPECT_LT(sumTri, sumTwo);
  EXPECT_GT(signedTwo / count, 0);
  // a pair beyond d_max: "far" (+inf), never garbage
  SurfacePoint far1 = randomPoint(0), far2;
  const Eigen::Vector3d p1 = surfacePosition(*mesh_, far1);
  for (int f = 0; f < mesh_->numFaces(); ++f) {
    far2 = randomPoint(f);
    if ((surfacePosition(*mesh_, far2) - p1).norm() > 1.5) break;
  }
  EXPECT_TRUE(std::isinf(sd(far1, far2, PointDistanceScheme::TwoLayerBarycentric)));
  EXPECT_TRUE(std::isinf(sd(far1, far2, PointDistanceScheme::Trilateration)));
}

TEST(SurfaceDistance, TrilaterationNearExactOnAPlane) {
  // flat metric + virtual-source vertex distances: trilateration recovers the Euclidean distance
  const TriangleMesh m = testing::planeGrid(30, 1.0, 0.25, 3);
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const GeodesicTable table = GeodesicTable::build(fim, 8 * h);
  const SurfaceDistance sd(m, table);
  uint64_t rng = 5;
  double sumTri = 0, sumTwo = 0, signedTwo = 0;
  int count = 0;
  while (count < 200) {
    SurfacePoint x, y;
    x.face = static_cast<int>(testing::uniform01(rng) * m.numFaces());
    y.face = static_cast<int>(testing::uniform01(rng) * m.numFaces());
    for (SurfacePoint* p : {&x, &y}) {
      double a = testing::uniform01(rng), b = testing::uniform01(rng);
      if (a + b > 1) { a = 1 - a; b = 1 - b; }
      p->bary = Eigen::Vector3d(1 - a - b, a, b);
    }
    const double exact = (surfacePosition(m, x) - surfacePosition(m, y)).norm();
    if (exact < 1 * h || exact > 6 * h) continue;
    const double tri = sd(x, y, PointDistanceScheme::Trilateration), two = sd(x, y);
    EXPECT_NEAR(sd(y, x), tri, 1e-3 * exact);  // 16-bit quantization of the table, amplified
    const double twoLayer = sd(x, y, PointDistanceScheme::TwoLayerBarycentric);
    EXPECT_EQ(two, tri);  // trilateration is the default
    sumTri += std::abs(tri - exact) / exact;
    sumTwo += std::abs(twoLayer - exact) / exact;
    signedTwo += (twoLayer - exact) / exact;
    ++count;
  }
  // measured 3.6e-4 vs 1.4e-2: what remains of trilateration is the 16-bit quantization of the
  // table (d_max / 131070) amplified by about (d / h)^2 through the two layers
  EXPECT_LT(sumTri / count, 8e-4);
  EXPECT_GT(sumTwo / count, 10 * sumTri / count);
  EXPECT_GT(signedTwo, 0);
}

}  // namespace
}  // namespace pssm
