// pssm-permute optimize.xml --test regression|random-effects|group-trend --permutations N
//              --output-dir DIR [--shard i/K] [--mpi]
// pssm-permute merge SHARD_DIR... --output-dir DIR
// Permutation tests that re-optimize the correspondences of every permutation
// (pssm/Optimize/PermutationTest.h; docs/algorithms/permutation-tests.md).
#include <cstdio>
#include <string>
#include <vector>

#ifdef PSSM_HAVE_MPI
#include <mpi.h>
#endif

#include "ToolMain.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/CovariateFile.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/PermutationTest.h"

namespace {

/// "i/K" (1 <= i <= K) -> (i - 1, K).
std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  int i = 0, k = 0;
  char extra = 0;
  if (slash == std::string::npos || std::sscanf(text.c_str(), "%d/%d%c", &i, &k, &extra) != 2 || k < 1 || i < 1 || i > k)
    throw pssm::InvalidArgument("--shard '" + text + "': expected i/K with 1 <= i <= K (e.g. 3/16)");
  return {i - 1, k};
}

/// The group label of every shape for the group-trend test: the `group` column of the parameter
/// file's <covariates_file> (its rows were checked against the inputs when the file was read).
std::vector<std::string> shapeGroups(const pssm::Parameters& p) {
  if (!p.given("covariates_file"))
    throw pssm::InvalidArgument(p.file() + ": the group-trend test needs <covariates_file> with a group column");
  const pssm::CovariateTable t = pssm::readCovariateCsv(p.getPath("covariates_file"));
  if (t.groups.empty())
    throw pssm::InvalidArgument(p.getPath("covariates_file") + ": no group column (the group-trend test needs one)");
  return t.groups;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pssm;
  tool::Tool tool("pssm-permute",
                  "Permutation tests that re-optimize the correspondences for every permutation: regression "
                  "(permute t), random-effects (permute the individuals of the shapes), group-trend (Hotelling T^2 "
                  "of the individuals' slopes and intercepts, permuting group labels). Split the permutations with "
                  "--shard i/K or MPI ranks (--mpi), then `pssm-permute merge`.");
  tool.addParameterFile(false);
  std::string test = "regression", outputDir, shard = "1/1";
  PermutationTestOptions o;
  int seed = 1;
  bool mpi = false;
  CLI::App& app = tool.app();
  app.add_option("--test", test, "regression | random-effects | group-trend");
  app.add_option("--permutations", o.permutations, "P: permutations besides the data as given (>= 1)");
  app.add_option("--output-dir", outputDir, "Directory for the per-permutation files and the result (required)");
  app.add_option("--modes", o.modes, "Leading PCA modes of the regression / group-trend statistic (Ch. 3 uses 2)");
  app.add_option("--seed", seed, "Permutation k uses Random(deriveSeed(seed, k))");
  app.add_option("--shard", shard, "i/K: compute the permutations k (0..P) with k mod K = i - 1");
  app.add_flag("--keep-particles", o.keepParticles, "Also write every permutation's particles under DIR/particles/");
#ifdef PSSM_HAVE_MPI
  app.add_flag("--mpi", mpi, "Split the permutations over the MPI ranks (run under mpirun); rank 0 writes the result");
#endif
  std::vector<std::string> shardDirs;
  CLI::App* merge = app.add_subcommand("merge", "Merge shard directories into DIR/permutation_test.json");
  merge->add_option("shard_dirs", shardDirs, "The shards' output directories")->required();
  merge->add_option("--output-dir", outputDir, "Where to write the result")->required();
  tool.addTable(optimizeParameterTable());
  return tool.main(argc, argv, [&]() -> int {
    if (merge->parsed()) {
      mergePermutationShards(shardDirs, outputDir);
      log::info("pssm-permute: merged " + std::to_string(shardDirs.size()) + " directories into " + outputDir +
                "/permutation_test.json");
      return 0;
    }
    if (tool.parameterFile().empty()) throw InvalidArgument("an optimize parameter file is required (or: merge DIR...)");
    if (outputDir.empty()) throw InvalidArgument("--output-dir is required");
    auto params = tool.load(optimizeParameterTable());
    if (!params) return 0;
    const OptimizeSettings settings = optimizeSettingsFrom(*params);
    o.test = permutationTestKind(test);
    o.seed = std::uint64_t(seed);
    std::tie(o.shard, o.shards) = parseShard(shard);
    if (o.test == PermutationTestKind::GroupTrend) o.groups = shapeGroups(*params);
    o.showProgress = tool.verbosity() > 0;
    int rank = 0;
#ifdef PSSM_HAVE_MPI
    if (mpi) {
      if (shard != "1/1") throw InvalidArgument("--mpi and --shard exclude each other (the ranks are the shards)");
      MPI_Init(&argc, &argv);
      int size = 1;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
      o.shard = rank;
      o.shards = size;
      o.mergeWhenComplete = false;
      if (rank != 0) o.showProgress = false;
    }
#endif
    int status = 0;
    PermutationShardSummary sum;
    try {
      sum = runPermutationShard(settings, *params, o, outputDir);
    } catch (...) {
#ifdef PSSM_HAVE_MPI
      if (mpi) MPI_Abort(MPI_COMM_WORLD, 2);
#endif
      throw;
    }
#ifdef PSSM_HAVE_MPI
    if (mpi) {
      MPI_Barrier(MPI_COMM_WORLD);  // every rank's files are in outputDir
      if (rank == 0) mergePermutationShards({outputDir}, outputDir);
      MPI_Finalize();
      sum.complete = true;
    }
#endif
    if (rank == 0)
      log::info("pssm-permute: " + std::to_string(sum.computed) + " permutations computed, " +
                std::to_string(sum.reused) + " reused; " + std::to_string(sum.secondsPerPermutation) +
                " s per permutation, shared phases " + std::to_string(sum.sharedSeconds) + " s" +
                (sum.complete ? "; result in " + outputDir + "/permutation_test.json"
                              : "; merge the shards with `pssm-permute merge`"));
    return status;
  });
}
