#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>

#include "pssm/Alignment/Procrustes.h"
#include "pssm/Common/Exceptions.h"

using namespace pssm;

namespace {

double uniform(std::mt19937_64& rng) { return double(rng() >> 11) * (1.0 / 9007199254740992.0); }

PointMatrix randomPoints(std::mt19937_64& rng, int n, int d) {
  PointMatrix P(n, d);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) P(i, k) = 20 * uniform(rng) - 10;
  return P;
}

Matrix randomRotation(std::mt19937_64& rng, int d) {
  Matrix A(d, d);
  for (int i = 0; i < d; ++i)
    for (int k = 0; k < d; ++k) A(i, k) = uniform(rng) - 0.5;
  Eigen::HouseholderQR<Matrix> qr(A);
  Matrix Q = qr.householderQ();
  if (Q.determinant() < 0) Q.col(0) *= -1;
  return Q;
}

SimilarityTransform randomSimilarity(std::mt19937_64& rng, int d, bool scaling) {
  SimilarityTransform t = SimilarityTransform::identity(d);
  t.rotation = randomRotation(rng, d);
  t.scale = scaling ? 0.5 + 1.5 * uniform(rng) : 1.0;
  for (int k = 0; k < d; ++k) t.translation(k) = 30 * uniform(rng) - 15;
  return t;
}

}  // namespace

TEST(Similarity, HomogeneousRoundTripAndInverse) {
  std::mt19937_64 rng(3);
  for (int d : {2, 3}) {
    const SimilarityTransform t = randomSimilarity(rng, d, true);
    const Matrix M = t.homogeneous();
    ASSERT_EQ(M.rows(), d + 1);
    const SimilarityTransform u = SimilarityTransform::fromHomogeneous(M);
    EXPECT_NEAR(u.scale, t.scale, 1e-12);
    EXPECT_LT((u.rotation - t.rotation).norm(), 1e-12);
    const PointMatrix P = randomPoints(rng, 7, d);
    EXPECT_LT((t.inverse().apply(t.apply(P)) - P).norm(), 1e-10);
    const SimilarityTransform v = randomSimilarity(rng, d, true);
    EXPECT_LT(((t * v).apply(P) - t.apply(v.apply(P))).norm(), 1e-10);
  }
}

TEST(Similarity, FromHomogeneousRejectsReflection) {
  Matrix M = Matrix::Identity(4, 4);
  M(0, 0) = -1;
  EXPECT_THROW(SimilarityTransform::fromHomogeneous(M), InvalidArgument);
  Matrix S = Matrix::Identity(3, 3);
  S(0, 0) = 2;  // anisotropic: not a similarity
  EXPECT_THROW(SimilarityTransform::fromHomogeneous(S), InvalidArgument);
}

TEST(AlignPoints, RecoversPlantedSimilarity) {
  std::mt19937_64 rng(5);
  for (int d : {2, 3})
    for (int trial = 0; trial < 20; ++trial) {
      const PointMatrix P = randomPoints(rng, 15, d);
      const SimilarityTransform t = randomSimilarity(rng, d, true);
      const SimilarityTransform e = alignPoints(P, t.apply(P), true);
      EXPECT_NEAR(e.scale, t.scale, 1e-10);
      EXPECT_LT((e.rotation - t.rotation).norm(), 1e-10);
      EXPECT_LT((e.translation - t.translation).norm(), 1e-9);
    }
}

TEST(AlignPoints, NeverReturnsAReflection) {
  // The target is a mirror image: the best proper rotation must still have det +1.
  std::mt19937_64 rng(6);
  for (int d : {2, 3}) {
    const PointMatrix P = randomPoints(rng, 12, d);
    PointMatrix Q = P;
    Q.col(0) *= -1;
    const SimilarityTransform e = alignPoints(P, Q, true);
    EXPECT_NEAR(e.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(GeneralizedProcrustes, RecoversPlantedSimilaritiesUpToCommonFrame) {
  std::mt19937_64 rng(7);
  for (int d : {2, 3})
    for (bool scaling : {false, true}) {
      const PointMatrix base = randomPoints(rng, 30, d);
      std::vector<PointMatrix> shapes;
      std::vector<SimilarityTransform> planted;
      for (int i = 0; i < 6; ++i) {
        planted.push_back(randomSimilarity(rng, d, scaling));
        shapes.push_back(planted.back().apply(base));
      }
      ProcrustesOptions opt;
      opt.scaling = scaling;
      const ProcrustesResult r = generalizedProcrustes(shapes, opt);
      EXPECT_TRUE(r.converged);
      // Identical shapes up to similarity: all aligned copies coincide exactly.
      EXPECT_LT(r.sumOfSquares, 1e-16 * base.squaredNorm());
      for (int i = 0; i < 6; ++i) {
        EXPECT_LT((r.transforms[i].apply(shapes[i]) - r.mean).norm(), 1e-8);
        EXPECT_NEAR(r.transforms[i].rotation.determinant(), 1.0, 1e-12);
        // T_i * planted_i is the same similarity for every i (the common frame).
        const SimilarityTransform c0 = r.transforms[0] * planted[0];
        const SimilarityTransform ci = r.transforms[i] * planted[i];
        EXPECT_NEAR(ci.scale, c0.scale, 1e-10);
        EXPECT_LT((ci.rotation - c0.rotation).norm(), 1e-9);
        EXPECT_LT((ci.translation - c0.translation).norm(), 1e-8);
      }
      if (scaling) {
        double logSum = 0;
        for (const auto& t : r.transforms) logSum += std::log(t.scale);
        EXPECT_NEAR(logSum, 0.0, 1e-10);  // geometric mean of the scales is 1
      } else {
        for (const auto& t : r.transforms) EXPECT_EQ(t.scale, 1.0);
      }
    }
}

TEST(GeneralizedProcrustes, SpheresOfDifferentSizeMeetAtGeometricMeanSize) {
  // The reference's sphere test: radii 10..40 scale to the geometric mean radius (about 22.13).
  std::mt19937_64 rng(8);
  const PointMatrix unit = [&] {
    PointMatrix P = randomPoints(rng, 40, 3);
    for (int i = 0; i < 40; ++i) P.row(i).normalize();
    return P;
  }();
  std::vector<PointMatrix> shapes;
  for (double r : {10.0, 20.0, 30.0, 40.0}) shapes.push_back(r * unit);
  const ProcrustesResult res = generalizedProcrustes(shapes, {});
  const double g = std::pow(10.0 * 20 * 30 * 40, 0.25);
  PointMatrix centred = unit;
  centred.rowwise() -= unit.colwise().mean();
  // Same orientation as every input (no rotation needed), size of the geometric mean radius.
  EXPECT_LT((res.mean - g * centred).norm(), 1e-8);
}

TEST(GeneralizedProcrustes, NoisyMirrorCohortKeepsProperRotations) {
  std::mt19937_64 rng(9);
  const PointMatrix base = randomPoints(rng, 25, 3);
  std::vector<PointMatrix> shapes;
  for (int i = 0; i < 5; ++i) {
    PointMatrix P = base + 0.1 * randomPoints(rng, 25, 3);
    if (i % 2) P.col(2) *= -1;  // mirrored members
    shapes.push_back(P);
  }
  const ProcrustesResult r = generalizedProcrustes(shapes, {});
  for (const auto& t : r.transforms) EXPECT_NEAR(t.rotation.determinant(), 1.0, 1e-12);
}

TEST(GeneralizedProcrustes, RotationAndTranslationSwitches) {
  std::mt19937_64 rng(10);
  const PointMatrix base = randomPoints(rng, 10, 3);
  std::vector<PointMatrix> shapes{base, randomSimilarity(rng, 3, true).apply(base)};
  ProcrustesOptions opt;
  opt.rotation = false;
  opt.scaling = false;
  const ProcrustesResult r = generalizedProcrustes(shapes, opt);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT((r.transforms[i].rotation - Matrix::Identity(3, 3)).norm(), 1e-15);
    const Vector c = shapes[i].colwise().mean().transpose();
    EXPECT_LT((r.transforms[i].translation + c).norm(), 1e-12);
  }
  opt.translation = false;
  const ProcrustesResult r2 = generalizedProcrustes(shapes, opt);
  for (const auto& t : r2.transforms) EXPECT_LT(t.translation.norm(), 1e-15);
}

TEST(GeneralizedProcrustes, RejectsBadInput) {
  std::vector<PointMatrix> shapes{PointMatrix::Zero(5, 3), PointMatrix::Zero(6, 3)};
  try {
    generalizedProcrustes(shapes, {});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "generalizedProcrustes: shape 1 is 6x3, shape 0 is 5x3");
  }
  std::vector<PointMatrix> tiny{PointMatrix::Zero(2, 3)};
  EXPECT_THROW(generalizedProcrustes(tiny, {}), InvalidArgument);
  PointMatrix bad = PointMatrix::Zero(5, 3);
  bad(2, 1) = std::nan("");
  EXPECT_THROW(generalizedProcrustes({bad}, {}), InvalidArgument);
  EXPECT_THROW(generalizedProcrustes({}, {}), InvalidArgument);
}

TEST(GeneralizedProcrustes, DeterministicAndDegenerateShapeSafe) {
  std::mt19937_64 rng(11);
  std::vector<PointMatrix> shapes{randomPoints(rng, 12, 3), randomPoints(rng, 12, 3),
                                  PointMatrix::Constant(12, 3, 2.0)};
  const ProcrustesResult a = generalizedProcrustes(shapes, {});
  const ProcrustesResult b = generalizedProcrustes(shapes, {});
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.transforms[i].homogeneous(), b.transforms[i].homogeneous());
    EXPECT_TRUE(a.transforms[i].homogeneous().allFinite());
  }
  EXPECT_EQ(a.transforms[2].scale, 1.0);
}
