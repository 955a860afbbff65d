#include <gtest/gtest.h>

#include <cmath>

#include "EllipsoidData.h"
#include "pssm/Analyze/Analysis.h"
#include "pssm/Analyze/GroupStatistics.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/Random.h"

using namespace pssm;

namespace {

// A cohort of 40 noisy copies of a 60-particle sphere; group "b" has its particles 0..9 pushed
// outwards by 0.5 along the radius (noise sd 0.1 per coordinate).
AnalysisResults sphereCohort() {
  const int M = 60, N = 40;
  PointMatrix base(M, 3);
  for (int j = 0; j < M; ++j) {  // Fibonacci sphere of radius 10
    const double z = 1 - 2 * (j + 0.5) / M, r = std::sqrt(1 - z * z), phi = j * 2.399963229728653;
    base.row(j) << 10 * r * std::cos(phi), 10 * r * std::sin(phi), 10 * z;
  }
  Random rng(5);
  AnalysisResults a;
  a.dims = 3;
  a.particles = M;
  a.particlesPerDomain = {M};
  a.shapes.resize(3 * M, N);
  for (int i = 0; i < N; ++i) {
    const bool b = i >= N / 2;
    a.subjectNames.push_back("s" + std::to_string(i));
    a.groupLabels.push_back(b ? "b" : "a");
    for (int j = 0; j < M; ++j)
      for (int d = 0; d < 3; ++d) {
        const double push = (b && j < 10) ? 0.5 * base(j, d) / 10.0 : 0.0;
        a.shapes(3 * j + d, i) = base(j, d) + push + 0.1 * rng.normal();
      }
  }
  return a;
}

}  // namespace

TEST(GroupStatistics, LocalisedDifferenceIsFoundAndSigned) {
  AnalysisResults a = sphereCohort();
  AnalysisSettings s;
  s.groups.permutations = 199;
  s.groups.particlePermutations = 199;
  s.groups.parallelAnalysisPermutations = 30;
  s.referenceSpecificitySamples = 50;
  s.evaluation.specificitySamples = 50;
  analyzeCohort(a, s);
  ASSERT_EQ(a.groupNames, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(a.groupComparisons.size(), 1u);
  const GroupComparison& c = a.groupComparisons.front();
  EXPECT_EQ(c.countA, 20);
  EXPECT_EQ(c.countB, 20);
  EXPECT_EQ(a.pairCorrection, "none");
  EXPECT_GE(c.modesUsed, 1);
  EXPECT_LT(c.fPValue, 1e-3);
  EXPECT_DOUBLE_EQ(c.permutationPValue, 1.0 / 200);
  for (int j = 0; j < 10; ++j) {
    EXPECT_NEAR(c.differenceMagnitude(j), 0.5, 0.15) << j;
    EXPECT_LT(c.particlePValuesFdr(j), 0.05) << j;
  }
  int falsePositives = 0;
  for (int j = 10; j < 60; ++j) falsePositives += c.particlePValuesFdr(j) < 0.05;
  EXPECT_LE(falsePositives, 2);
  EXPECT_NEAR(c.ldaDirection.norm(), 1.0, 1e-12);
  // The mean surface is reconstructed from an icosphere, so outward normals exist and the pushed
  // particles move outwards.
  ASSERT_EQ(a.meanNormals.rows(), 60);
  ASSERT_EQ(c.normalDisplacement.size(), 60);
  for (int j = 0; j < 60; ++j) {
    // The normal of the sphere at particle j is its radial direction.
    const Eigen::RowVector3d radial = a.toPoints(a.mean).row(j).normalized();
    EXPECT_GT(a.meanNormals.row(j).dot(radial), 0.98) << j;
  }
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(c.normalDisplacement(j), 0.5, 0.15) << j;
  for (int j = 10; j < 60; ++j) EXPECT_NEAR(c.normalDisplacement(j), 0.0, 0.15) << j;
}

TEST(GroupStatistics, NormalsAtNearestVerticesOfATetrahedron) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V(4, 3);
  V << 1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1;
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> F(4, 3);
  F << 0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2;  // counter-clockwise seen from outside
  PointMatrix p(1, 3);
  p << 2, 2, 2;
  const PointMatrix n = normalsAtNearestVertices(V, F, p);
  EXPECT_NEAR(n(0, 0), 1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(n(0, 1), 1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(n(0, 2), 1 / std::sqrt(3.0), 1e-12);
}

TEST(GroupStatistics, ThreeGroupsArePairwiseWithFdrAndSmallGroupsRejected) {
  const Matrix P = test::ellipsoidShapes();
  AnalysisResults a;
  a.dims = 3;
  a.particles = int(P.rows() / 3);
  a.particlesPerDomain = {a.particles};
  a.shapes = P;
  for (int i = 0; i < 15; ++i) {
    a.subjectNames.push_back("e" + std::to_string(i));
    a.groupLabels.push_back(std::string(1, char('x' + i % 3)));
  }
  AnalysisSettings s;
  s.groups = {99, 49, 20, 95, 3};
  s.referenceSpecificitySamples = 20;
  s.evaluation.specificitySamples = 20;
  analyzeCohort(a, s);
  ASSERT_EQ(a.groupComparisons.size(), 3u);
  EXPECT_EQ(a.pairCorrection, "fdr_bh");
  for (const auto& c : a.groupComparisons) {
    EXPECT_GE(c.permutationPValueAdjusted, c.permutationPValue);
    EXPECT_LE(c.modesUsed, c.countA + c.countB - 2);
    EXPECT_TRUE(std::isfinite(c.fPValue));
  }
  a.groupLabels[0] = "lonely";
  try {
    analyzeCohort(a, s);
    FAIL() << "a group of one member must be rejected";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("group 'lonely' has 1 member"), std::string::npos) << e.what();
  }
}
