#pragma once
// Permutation tests that re-optimize the correspondences of every permutation (dissertation
// Ch. 3 "Permutation Test of Significance", Ch. 4 §3.3-3.4; docs/algorithms/permutation-tests.md):
//
//   regression      permute the explanatory value t over the shapes, redo the regression phase;
//                   statistic F of the regression of the leading PCA modes' scores on t.
//   random-effects  permute the assignment of shapes to individuals (t stays with its shape),
//                   redo the mixed-effects phase; statistic V_epsilon (Ch. 4 §3.3), small = extreme.
//   group-trend     Hotelling T^2 between two groups of the individuals' trends (fixed + random
//                   effects), once for the slopes and once for the intercepts, on the leading PCA
//                   modes of those trends; the group labels of the individuals are permuted. The
//                   correspondence optimization does not see group labels, so it runs once (k = 0)
//                   and every permutation reuses it.
//
// Permutation k = 0 is the data as given; k = 1..P are permutations, each a pure function of
// (inputs, seed, k): Fisher-Yates with Random(deriveSeed(seed, k)) (Statistics/Hotelling.h's
// permutedLabels). The phases before the shape model's phase (the split rounds, adaptivity and
// any mean-model iterations) do not depend on t or on the subjects; they run once per process
// and every permutation continues from their end state, which gives the same particles as a cold
// run of pssm-optimize with the permuted inputs (a test checks it byte for byte).
//
// Files (all written atomically): DIR/permutations/perm_<k>.json, one per permutation computed
// (this is what --resume and merge read), DIR/permute_config.json (what the shard ran),
// DIR/permute_timing.json (seconds, not part of the result; permute_timing_<i>-of-<K>.json
// for shard i of K), and, once every k in 0..P is
// present, DIR/permutation_test.json and DIR/null_distribution.csv, which are identical however
// the permutations were split (serial, shards + merge, MPI ranks).
#include <cstdint>
#include <string>
#include <vector>

#include "pssm/IO/Parameters.h"
#include "pssm/Optimize/OptimizeParameters.h"

namespace pssm {

enum class PermutationTestKind { Regression, RandomEffects, GroupTrend };

/// "regression", "random-effects", "group-trend".
std::string permutationTestName(PermutationTestKind kind);
/// InvalidArgument naming the known tests for anything else.
PermutationTestKind permutationTestKind(const std::string& name);

struct PermutationTestOptions {
  PermutationTestKind test = PermutationTestKind::Regression;
  int permutations = 100;  ///< P >= 1
  int modes = 2;           ///< regression and group-trend: leading PCA modes (Ch. 3 uses two)
  std::uint64_t seed = 1;
  int shard = 0, shards = 1;  ///< this process computes the k in 0..P with k % shards == shard
  /// group-trend: a group label per shape (constant within an individual; two distinct labels)
  std::vector<std::string> groups;
  bool showProgress = true;
  /// Write each computed permutation's particles to DIR/particles/perm_<k>/ (local and world).
  bool keepParticles = false;
  /// Write the result files when the directory holds every k after this shard (false for MPI
  /// ranks sharing one directory: rank 0 merges once all have finished).
  bool mergeWhenComplete = true;
};

/// Checks the options alone (InvalidArgument: P < 1, modes < 1, shard not in [0, shards)).
void validatePermutationTestOptions(const PermutationTestOptions& options);

struct PermutationShardSummary {
  int computed = 0;        ///< permutations computed by this call
  int reused = 0;          ///< found in DIR already (resume)
  double sharedSeconds = 0;        ///< the shared phases
  double secondsPerPermutation = 0;  ///< mean over the computed ones
  bool complete = false;   ///< DIR now holds every k and the result files
};

/// Compute this shard's permutations into outputDir. Permutation files of the same configuration
/// (parameters, test, modes, seed, groups; not P) are reused, so rerunning with a larger P extends
/// a finished run and a smaller P takes the first P + 1 of a larger one. `settings` come from the optimize parameter
/// file `params` (their output_dir is not used). Skips the permutations whose files are already in
/// outputDir from the same configuration (resume); InvalidArgument when outputDir holds files of
/// another configuration. Writes the result files when outputDir then holds every k.
PermutationShardSummary runPermutationShard(const OptimizeSettings& settings, const Parameters& params,
                                            const PermutationTestOptions& options, const std::string& outputDir);

/// Read the per-permutation files of `shardDirs`, check that they come from one configuration
/// and hold every k in 0..P (a k found twice must agree), and write outputDir's
/// permutation_test.json and null_distribution.csv. InvalidArgument naming the missing
/// permutations or the differing file otherwise.
void mergePermutationShards(const std::vector<std::string>& shardDirs, const std::string& outputDir);

}  // namespace pssm
