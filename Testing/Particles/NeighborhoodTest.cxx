#include <gtest/gtest.h>

#include "TestShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Particles/Neighborhood.h"

using namespace pssm;
using namespace pssm::test;

namespace {

template <unsigned D>
std::vector<Neighbor> bruteForce(const std::vector<PointD<D>>& pts, const PointD<D>& x,
                                 double r, int exclude) {
  std::vector<Neighbor> out;
  for (int j = 0; j < int(pts.size()); ++j) {
    const double d = (pts[std::size_t(j)] - x).norm();
    if (j != exclude && d > 0 && d < r) out.push_back({j, d});
  }
  return out;
}

template <unsigned D>
void compareWithBruteForce(unsigned seed) {
  std::mt19937_64 rng(seed);
  for (double cell : {0.3, 1.0, 4.0}) {
    HashGrid<D> grid(cell);
    std::vector<PointD<D>> pts;
    PositionsD<D> P(300, int(D));
    for (int i = 0; i < 300; ++i) {
      PointD<D> p;
      for (unsigned a = 0; a < D; ++a) p(a) = 20 * uniform(rng) - 10;
      if (i % 50 == 7) p = pts.back();  // some coincident points
      pts.push_back(p);
      P.row(i) = p.transpose();
    }
    grid.rebuild(P);
    std::vector<Neighbor> got;
    for (int q = 0; q < 400; ++q) {
      // Gauss-Seidel style: move one particle, then query.
      const int i = int(rng() % 300);
      PointD<D> np = pts[std::size_t(i)];
      for (unsigned a = 0; a < D; ++a) np(a) += 3 * (uniform(rng) - 0.5);
      pts[std::size_t(i)] = np;
      grid.update(i, np);
      const double r = 0.05 + 12 * uniform(rng) * uniform(rng);
      const int j = int(rng() % 300);
      if (q % 2)
        grid.query(pts[std::size_t(j)], r, j, got);
      else  // same answer while the cell size follows the radii (rehashes happen here)
        grid.queryAdapting(pts[std::size_t(j)], r, j, got);
      const auto want = bruteForce<D>(pts, pts[std::size_t(j)], r, j);
      ASSERT_EQ(got.size(), want.size()) << "cell " << cell << " radius " << r;
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_EQ(got[k].index, want[k].index);
        ASSERT_DOUBLE_EQ(got[k].distance, want[k].distance);
      }
    }
  }
}

}  // namespace

TEST(HashGrid, EqualsBruteForce3D) { compareWithBruteForce<3>(1); }
TEST(HashGrid, EqualsBruteForce2D) { compareWithBruteForce<2>(2); }

TEST(HashGrid, RebuiltGridAnswersIdentically) {
  // Results are sorted by index, so a grid with a different history gives the same answer.
  std::mt19937_64 rng(3);
  PositionsD<3> P(200, 3);
  for (int i = 0; i < 200; ++i) P.row(i) = (10 * randomUnit<3>(rng)).transpose();
  HashGrid<3> a(2.0), b(2.0);
  a.rebuild(P);
  for (int i = 0; i < 200; ++i) a.update(i, PointD<3>(P.row(199 - i).transpose()));
  PositionsD<3> R = P.colwise().reverse();
  b.rebuild(R);
  std::vector<Neighbor> na, nb;
  for (int i = 0; i < 200; ++i) {
    a.query(a.point(i), 5.0, i, na);
    b.query(b.point(i), 5.0, i, nb);
    ASSERT_EQ(na.size(), nb.size());
    for (std::size_t k = 0; k < na.size(); ++k) ASSERT_EQ(na[k].index, nb[k].index);
  }
  EXPECT_THROW(HashGrid<3>(0.0), InvalidArgument);
  // queryAdapting moves the cell size toward the radii asked for.
  HashGrid<3> c(0.5);
  c.rebuild(P);
  for (int i = 0; i < 50; ++i) c.queryAdapting(c.point(i), 6.0, i, na);
  EXPECT_GT(c.cellSize(), 3.0);
  EXPECT_LE(c.cellSize(), 6.0);
}

TEST(AngularWeight, ReferenceFormula) {
  const PointD<3> n(0, 0, 1);
  EXPECT_EQ(angularWeight<3>(n, n), 1.0);
  EXPECT_EQ(angularWeight<3>(n, PointD<3>(0, std::sqrt(1 - 0.09), 0.3)), 1.0);  // c = cutoff
  // c = 0: cos(0.3/1.3 * pi/2)
  EXPECT_NEAR(angularWeight<3>(n, PointD<3>(1, 0, 0)), std::cos(0.3 / 1.3 * M_PI / 2), 1e-15);
  EXPECT_EQ(angularWeight<3>(n, PointD<3>(0, 0, -1)), 0.0);  // opposite sides of a thin wall
}
