#include "pssm/Statistics/GroupTests.h"

#include <algorithm>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Statistics/MultipleTesting.h"
#include "pssm/Statistics/Random.h"

namespace pssm {

ParticleTestResult particleHotelling(const Matrix& shapes, int dims, const std::vector<int>& group,
                                     const PermutationOptions& options) {
  if (dims < 1 || shapes.rows() % dims != 0)
    throw InvalidArgument("particleHotelling: " + std::to_string(shapes.rows()) + " rows are not a multiple of dims " +
                          std::to_string(dims));
  if (options.permutations < 1) throw InvalidArgument("particleHotelling: permutations must be >= 1");
  const Eigen::Index M = shapes.rows() / dims;
  ParticleTestResult r;
  r.t2.resize(M);
  r.pValues.resize(M);

  std::vector<WhitenedBlock> blocks;
  blocks.reserve(std::size_t(M));
  for (Eigen::Index j = 0; j < M; ++j) {
    const Matrix Xj = shapes.middleRows(j * dims, dims);
    r.t2(j) = hotellingT2(Xj, group);  // validates labels
    blocks.emplace_back(Xj);
  }
  Vector observed(M);
  for (Eigen::Index j = 0; j < M; ++j) observed(j) = blocks[std::size_t(j)].q(group);

  // exceed(j, k) per slot, summed in a fixed order afterwards.
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic> exceed(M, options.permutations);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < options.permutations; ++k) {
    const std::vector<int> labels = permutedLabels(group, options.seed, k);
    for (Eigen::Index j = 0; j < M; ++j)
      exceed(j, k) = blocks[std::size_t(j)].q(labels) >= observed(j) * (1.0 - 1e-10) ? 1 : 0;
  }
  for (Eigen::Index j = 0; j < M; ++j) r.pValues(j) = permutationPValue(exceed.row(j).sum(), options.permutations);
  r.pValuesFdr = benjaminiHochberg(r.pValues);
  return r;
}

std::vector<PairwiseTest> pairwiseHotelling(const Matrix& X, const std::vector<int>& labels,
                                            const PermutationOptions& options) {
  if (Eigen::Index(labels.size()) != X.cols())
    throw InvalidArgument("pairwiseHotelling: " + std::to_string(labels.size()) + " labels for " +
                          std::to_string(X.cols()) + " observations");
  if (X.rows() < 1) throw InvalidArgument("pairwiseHotelling: no variables");
  const int G = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
  std::vector<int> counts(std::size_t(std::max(G, 0)), 0);
  for (int l : labels) {
    if (l < 0) throw InvalidArgument("pairwiseHotelling: negative group label");
    ++counts[std::size_t(l)];
  }
  if (G < 2) throw InvalidArgument("pairwiseHotelling: need at least 2 groups");
  for (int g = 0; g < G; ++g)
    if (counts[std::size_t(g)] < 2)
      throw InvalidArgument("pairwiseHotelling: group " + std::to_string(g) + " has " +
                            std::to_string(counts[std::size_t(g)]) + " member(s); each group needs at least 2");

  std::vector<PairwiseTest> tests;
  int pairIndex = 0;
  for (int a = 0; a < G; ++a)
    for (int b = a + 1; b < G; ++b, ++pairIndex) {
      PairwiseTest t;
      t.groupA = a;
      t.groupB = b;
      std::vector<Eigen::Index> members;
      std::vector<int> group;
      for (std::size_t i = 0; i < labels.size(); ++i)
        if (labels[i] == a || labels[i] == b) {
          members.push_back(Eigen::Index(i));
          group.push_back(labels[i] == b ? 1 : 0);
        }
      const int n = int(members.size());
      t.modesUsed = int(std::min<Eigen::Index>(X.rows(), n - 2));
      Matrix Xp(t.modesUsed, n);
      for (int i = 0; i < n; ++i) Xp.col(i) = X.col(members[std::size_t(i)]).head(t.modesUsed);
      t.parametric = hotellingTwoSample(Xp, group);
      PermutationOptions pairOptions = options;
      pairOptions.seed = deriveSeed(options.seed, 1000003ULL + std::uint64_t(pairIndex));
      t.permutationPValue = hotellingPermutationPValue(Xp, group, pairOptions);
      t.ldaDirection = ldaDirection(Xp, group);
      tests.push_back(std::move(t));
    }
  Vector raw(Eigen::Index(tests.size()));
  for (std::size_t i = 0; i < tests.size(); ++i) raw(Eigen::Index(i)) = tests[i].permutationPValue;
  const Vector adjusted = benjaminiHochberg(raw);
  for (std::size_t i = 0; i < tests.size(); ++i) tests[i].adjustedPValue = adjusted(Eigen::Index(i));
  return tests;
}

}  // namespace pssm
