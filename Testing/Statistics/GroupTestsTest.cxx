#include <gtest/gtest.h>

#include <omp.h>

#include "SyntheticData.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Threads.h"
#include "pssm/Statistics/GroupTests.h"
#include "pssm/Statistics/MultipleTesting.h"

using namespace pssm;

TEST(BenjaminiHochberg, HandWorkedExample) {
  // sorted: 0.005 (r=1), 0.01 (r=2), 0.03 (r=3), 0.04 (r=4); m p / r = 0.02, 0.02, 0.04, 0.04;
  // running minimum from the top leaves them unchanged.
  const Vector p = Eigen::Vector4d(0.01, 0.04, 0.03, 0.005);
  const Vector adj = benjaminiHochberg(p);
  EXPECT_NEAR(adj(0), 0.02, 1e-15);
  EXPECT_NEAR(adj(1), 0.04, 1e-15);
  EXPECT_NEAR(adj(2), 0.04, 1e-15);
  EXPECT_NEAR(adj(3), 0.02, 1e-15);
  // Monotone step-up: 0.5 at rank 2 of 2 is 0.5, 0.45 at rank 1 becomes min(0.9, 0.5) = 0.5.
  const Vector adj2 = benjaminiHochberg(Eigen::Vector2d(0.45, 0.5));
  EXPECT_NEAR(adj2(0), 0.5, 1e-15);
  EXPECT_NEAR(adj2(1), 0.5, 1e-15);
  EXPECT_THROW(benjaminiHochberg(Eigen::Vector2d(0.1, 1.5)), InvalidArgument);
}

namespace {
// 30 particles in 3D, 10 + 10 shapes; particles 0..4 of group B are shifted by 3 sd along x.
Matrix shiftedCohort(std::vector<int>& group) {
  Matrix X = test::gaussianMatrix(90, 20, 1.0, 31);
  group.assign(20, 0);
  for (int i = 10; i < 20; ++i) {
    group[std::size_t(i)] = 1;
    for (int j = 0; j < 5; ++j) X(3 * j, i) += 3.0;
  }
  return X;
}
}  // namespace

TEST(ParticleHotelling, FindsShiftedParticlesWithFdr) {
  std::vector<int> group;
  const Matrix X = shiftedCohort(group);
  const ParticleTestResult r = particleHotelling(X, 3, group, {999, 2});
  ASSERT_EQ(r.pValues.size(), 30);
  for (int j = 0; j < 5; ++j) {
    EXPECT_LT(r.pValuesFdr(j), 0.05) << j;
    EXPECT_NEAR(r.t2(j), hotellingT2(X.middleRows(3 * j, 3), group), 1e-12 * r.t2(j));
  }
  int falseDiscoveries = 0;
  for (int j = 5; j < 30; ++j) falseDiscoveries += r.pValuesFdr(j) < 0.05;
  EXPECT_LE(falseDiscoveries, 1);
  for (int j = 0; j < 30; ++j) {
    EXPECT_GE(r.pValuesFdr(j), r.pValues(j));
    EXPECT_GE(r.pValues(j), 1.0 / 1000);
  }
}

TEST(ParticleHotelling, SameResultWhateverTheThreadCount) {
  std::vector<int> group;
  const Matrix X = shiftedCohort(group);
  setThreadCount(1);
  const ParticleTestResult a = particleHotelling(X, 3, group, {199, 9});
  setThreadCount(2);
  const ParticleTestResult b = particleHotelling(X, 3, group, {199, 9});
  setThreadCount(0);
  EXPECT_EQ(a.pValues, b.pValues);
  EXPECT_EQ(a.t2, b.t2);
}

TEST(PairwiseHotelling, ThreeGroupsOneShifted) {
  // Groups 0 and 2 share a mean; group 1 is shifted along the first variable by 4 sd.
  Matrix X = test::gaussianMatrix(3, 36, 1.0, 57);
  std::vector<int> labels(36);
  for (int i = 0; i < 36; ++i) {
    labels[std::size_t(i)] = i % 3;
    if (i % 3 == 1) X(0, i) += 4.0;
  }
  const auto tests = pairwiseHotelling(X, labels, {999, 4});
  ASSERT_EQ(tests.size(), 3u);
  EXPECT_EQ(tests[0].groupA, 0);
  EXPECT_EQ(tests[0].groupB, 1);
  EXPECT_EQ(tests[2].groupA, 1);
  EXPECT_EQ(tests[2].groupB, 2);
  EXPECT_LT(tests[0].adjustedPValue, 0.01);
  EXPECT_LT(tests[2].adjustedPValue, 0.01);
  EXPECT_GT(tests[1].parametric.pValue, 0.05);
  for (const auto& t : tests) {
    EXPECT_EQ(t.modesUsed, 3);
    EXPECT_GE(t.adjustedPValue, t.permutationPValue);
  }
  // The discriminant of 0 vs 1 points along +x (group 1 is larger there).
  EXPECT_GT(tests[0].ldaDirection(0), 0.9);
  labels[0] = 3;  // a group of one member
  EXPECT_THROW(pairwiseHotelling(X, labels, {99, 4}), InvalidArgument);
}
