// pssm-permute (issue 11 item 5): permutation tests that re-optimize every permutation. Spheres whose
// radius grows with t (regression) or with an individual offset (random effects), small runs.
// Checked: a permutation continued from the shared phases gives the particles of a cold
// pssm-optimize run with the permuted inputs (byte for byte); serial, sharded + merged, resumed and
// MPI runs write byte-identical result files; the unpermuted statistic is the most extreme one when
// the effect is real; bad input exits 2 naming what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "OptimizeTestSupport.h"
#include "pssm/IO/ParticleFile.h"

using namespace pssm;
using namespace pssm::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kRun =
    "<number_of_particles>16</number_of_particles>\n<iterations_per_split>6</iterations_per_split>\n"
    "<optimization_iterations>12</optimization_iterations>\n<starting_regularization>10</starting_regularization>\n"
    "<ending_regularization>0.1</ending_regularization>\n<procrustes_interval>2</procrustes_interval>\n"
    "<procrustes_scaling>0</procrustes_scaling>\n<checkpointing_interval>0</checkpointing_interval>\n"
    "<save_init_splits>0</save_init_splits>\n";

/// Spheres of radius r_i centred at the origin on 28^3 voxels.
std::vector<std::string> makeSpheres(const std::string& dir, const std::vector<double>& radii) {
  std::vector<std::string> files;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    files.push_back(dir + "/s" + std::to_string(i) + ".nrrd");
    const double r = radii[i];
    writeAnalyticDT<3>(files.back(), 28, 1.0, [&](const PointD<3>& x) { return x.norm() - r; });
  }
  return files;
}

std::string listOf(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += formatDouble17(x) + " ";
  return s;
}

std::string xmlFor(const std::vector<std::string>& inputs, const std::vector<double>& t, const std::string& extra) {
  std::string s = "<?xml version=\"1.0\" ?>\n<inputs>\n";
  for (const auto& f : inputs) s += fs::path(f).filename().string() + "\n";
  return s + "</inputs>\n<explanatory_variable>" + listOf(t) + "</explanatory_variable>\n<output_dir>out</output_dir>\n" +
         kRun + extra;
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string permute(const std::string& args) { return std::string(PSSM_TOOL_DIR) + "/pssm-permute --quiet " + args; }

/// Regression cohort: 6 spheres, r = 5 + 0.6 t with t = 0..5 (noise from particle placement only).
struct RegressionCohort {
  std::string dir, xml;
  std::vector<std::string> inputs;
  std::vector<double> t;
};

RegressionCohort regressionCohort(const std::string& name) {
  RegressionCohort c;
  c.dir = freshDirectory(name);
  std::vector<double> radii;
  for (int i = 0; i < 6; ++i) {
    c.t.push_back(i);
    radii.push_back(5.0 + 0.6 * i);
  }
  c.inputs = makeSpheres(c.dir, radii);
  c.xml = c.dir + "/params.xml";
  std::ofstream(c.xml) << xmlFor(c.inputs, c.t, "");
  return c;
}

}  // namespace

// Permutation 0 continued from the shared phases ends in the particles of the plain run, and
// permutation k in those of a cold pssm-optimize run whose explanatory_variable is permuted as the
// permutation file says: the shared phases do not depend on t, so starting from them is exact.
TEST(PermuteTool, RegressionPermutationsEqualColdRunsOfThePermutedInputs) {
  const RegressionCohort c = regressionCohort("permute-cold");
  ASSERT_EQ(run(permute(c.xml + " --test regression --permutations 3 --keep-particles --output-dir " + c.dir + "/perm")), 0);
  // the plain run
  ASSERT_EQ(run(std::string(PSSM_TOOL_DIR) + "/pssm-optimize --quiet " + c.xml), 0);
  for (int i = 0; i < 6; ++i) {
    const std::string name = "s" + std::to_string(i) + "_local.particles";
    EXPECT_EQ(readFileBytes(c.dir + "/out/" + name), readFileBytes(c.dir + "/perm/particles/perm_000000/" + name)) << name;
    EXPECT_EQ(readFileBytes(c.dir + "/out/" + name), readFileBytes(c.dir + "/perm/unpermuted/" + name)) << name;
  }
  // the unpermuted model's files as pssm-optimize writes them
  for (const std::string f : {"slope", "intercept", "regression.json"})
    EXPECT_EQ(readFileBytes(c.dir + "/out/" + f), readFileBytes(c.dir + "/perm/unpermuted/" + f)) << f;
  // permutation 2, cold
  const json p2 = json::parse(readFileBytes(c.dir + "/perm/permutations/perm_000002.json"));
  const auto perm = p2.at("permutation").get<std::vector<int>>();
  ASSERT_EQ(perm.size(), 6u);
  std::vector<double> tk;
  bool moved = false;
  for (int n = 0; n < 6; ++n) {
    tk.push_back(c.t[std::size_t(perm[std::size_t(n)])]);
    moved = moved || perm[std::size_t(n)] != n;
  }
  EXPECT_TRUE(moved);
  fs::create_directories(c.dir + "/cold");
  std::string xml = xmlFor(c.inputs, tk, "");
  xml.replace(xml.find("<output_dir>out"), std::string("<output_dir>out").size(), "<output_dir>cold");
  std::ofstream(c.dir + "/cold.xml") << xml;
  ASSERT_EQ(run(std::string(PSSM_TOOL_DIR) + "/pssm-optimize --quiet " + c.dir + "/cold.xml"), 0);
  for (int i = 0; i < 6; ++i) {
    const std::string name = "s" + std::to_string(i) + "_world.particles";
    EXPECT_EQ(readFileBytes(c.dir + "/cold/" + name), readFileBytes(c.dir + "/perm/particles/perm_000002/" + name)) << name;
  }
  // the result: the observed F (radius exactly linear in t) beats every permutation
  const json r = json::parse(readFileBytes(c.dir + "/perm/permutation_test.json"));
  EXPECT_EQ(r.at("test"), "regression");
  EXPECT_EQ(r.at("statistic_name"), "F");
  EXPECT_EQ(r.at("permutations"), 3);
  EXPECT_GT(r.at("statistic").get<double>(), r.at("null_max").get<double>());
  EXPECT_DOUBLE_EQ(r.at("p_value").get<double>(), 0.25);  // (0 + 1) / (3 + 1)
  EXPECT_GT(r.at("unpermuted").at("r_squared").get<double>(), 0.9);
  EXPECT_LT(r.at("unpermuted").at("p_parametric").get<double>(), 0.01);
  EXPECT_NE(r.at("p_value_definition").get<std::string>().find("(B + 1) / (P + 1)"), std::string::npos);
}

// Serial, two shards merged, and a resumed run (one permutation file removed, one shard re-run)
// write the same bytes; the MPI build under mpirun with 2 ranks too.
TEST(PermuteTool, SerialShardedResumedAndMpiRunsWriteIdenticalResults) {
  const RegressionCohort c = regressionCohort("permute-shards");
  const std::string args = c.xml + " --test regression --permutations 4 --threads 1 ";
  ASSERT_EQ(run(permute(args + "--output-dir " + c.dir + "/serial")), 0);
  ASSERT_EQ(run(permute(args + "--shard 1/2 --output-dir " + c.dir + "/a")), 0);
  ASSERT_EQ(run(permute(args + "--shard 2/2 --output-dir " + c.dir + "/b")), 0);
  EXPECT_FALSE(fs::exists(c.dir + "/a/permutation_test.json"));  // a shard alone is incomplete
  ASSERT_EQ(run(permute("merge " + c.dir + "/a " + c.dir + "/b --output-dir " + c.dir + "/merged")), 0);
  for (const std::string f : {"permutation_test.json", "null_distribution.csv"})
    EXPECT_EQ(readFileBytes(c.dir + "/serial/" + f), readFileBytes(c.dir + "/merged/" + f)) << f;
  // shard a holds k = 0, 2, 4; b holds 1, 3
  EXPECT_TRUE(fs::exists(c.dir + "/a/permutations/perm_000004.json"));
  EXPECT_TRUE(fs::exists(c.dir + "/b/permutations/perm_000003.json"));
  EXPECT_FALSE(fs::exists(c.dir + "/b/permutations/perm_000000.json"));
  // resume: the missing permutation is recomputed, the others reused
  fs::remove(c.dir + "/b/permutations/perm_000003.json");
  ASSERT_EQ(run(permute("merge " + c.dir + "/a " + c.dir + "/b --output-dir " + c.dir + "/m2 2> " + c.dir + "/merr.txt")), 2);
  EXPECT_NE(readFileBytes(c.dir + "/merr.txt").find("1 of the 5 permutations are missing (k = 3)"), std::string::npos)
      << readFileBytes(c.dir + "/merr.txt");
  ASSERT_EQ(run(permute(args + "--shard 2/2 --output-dir " + c.dir + "/b")), 0);
  const json timing = json::parse(readFileBytes(c.dir + "/b/permute_timing_2-of-2.json"));
  EXPECT_EQ(timing.at("computed"), 1);
  EXPECT_EQ(timing.at("reused"), 1);
  ASSERT_EQ(run(permute("merge " + c.dir + "/a " + c.dir + "/b --output-dir " + c.dir + "/m2")), 0);
  EXPECT_EQ(readFileBytes(c.dir + "/serial/permutation_test.json"), readFileBytes(c.dir + "/m2/permutation_test.json"));
  // another thread count: the same bytes
  ASSERT_EQ(run(permute(c.xml + " --test regression --permutations 4 --threads 2 --output-dir " + c.dir + "/t2")), 0);
  EXPECT_EQ(readFileBytes(c.dir + "/serial/permutation_test.json"), readFileBytes(c.dir + "/t2/permutation_test.json"));
#ifdef PSSM_PERMUTE_MPI
  ASSERT_EQ(run("OMPI_MCA_plm=isolated OMPI_MCA_btl=self,vader OMPI_MCA_rmaps_base_oversubscribe=1 "
                "mpirun --allow-run-as-root --oversubscribe -np 2 " +
                permute(args + "--mpi --output-dir " + c.dir + "/mpi")),
            0);
  for (const std::string f : {"permutation_test.json", "null_distribution.csv"})
    EXPECT_EQ(readFileBytes(c.dir + "/serial/" + f), readFileBytes(c.dir + "/mpi/" + f)) << f;
#else
  GTEST_SKIP() << "pssm-permute was built without MPI";
#endif
}

// A shape-to-individual assignment that matches the data (each individual has its own radius
// offset) has a smaller V_epsilon than every permuted assignment.
TEST(PermuteTool, RandomEffectsOfRealIndividualsBeatPermutedAssignments) {
  const std::string dir = freshDirectory("permute-lme");
  std::vector<double> radii, t;
  const double offset[4] = {0.0, 1.6, -1.2, 0.8};
  for (int i = 0; i < 4; ++i)
    for (int v = 0; v < 3; ++v) {
      t.push_back(v);
      radii.push_back(6.0 + offset[i] + 0.4 * v);
    }
  const auto inputs = makeSpheres(dir, radii);
  std::ofstream(dir + "/params.xml") << xmlFor(inputs, t, "<timepts_per_subject>3</timepts_per_subject>\n");
  ASSERT_EQ(run(permute(dir + "/params.xml --test random-effects --permutations 4 --output-dir " + dir + "/perm")), 0);
  const json r = json::parse(readFileBytes(dir + "/perm/permutation_test.json"));
  EXPECT_EQ(r.at("statistic_name"), "v_epsilon");
  std::cout << "V_epsilon " << r.at("statistic") << ", permuted " << r.at("null_min") << " .. " << r.at("null_max") << "\n";
  EXPECT_LT(r.at("statistic").get<double>(), r.at("null_min").get<double>());
  EXPECT_DOUBLE_EQ(r.at("p_value").get<double>(), 0.2);
  // permutation 1 assigns shapes to individuals differently, keeping each individual's 3 visits
  const json p1 = json::parse(readFileBytes(dir + "/perm/permutations/perm_000001.json"));
  EXPECT_EQ(p1.at("permutation").size(), 12u);
}

// Two groups of 3 individuals x 3 visits: group b grows by 0.8 per unit t, group a not; the
// intercepts (individual offsets) are alike. The slopes' T^2 beats every relabelling, the
// intercepts' does not. Groups and subjects come from <covariates_file>.
TEST(PermuteTool, GroupTrendSeparatesSlopesNotIntercepts) {
  const std::string dir = freshDirectory("permute-groups");
  std::vector<double> radii;
  std::string csv = "subject,group,t\n";
  const double offset[6] = {0.0, 1.0, -1.0, 0.1, 0.9, -1.1};
  for (int i = 0; i < 6; ++i)
    for (int v = 0; v < 3; ++v) {
      const double growth = i < 3 ? 0.0 : 0.8;
      radii.push_back(6.0 + offset[i] + growth * v);
      csv += "ind" + std::to_string(i) + "," + (i < 3 ? "a" : "b") + "," + std::to_string(v) + "\n";
    }
  const auto inputs = makeSpheres(dir, radii);
  std::ofstream(dir + "/cov.csv") << csv;
  std::string xml = "<?xml version=\"1.0\" ?>\n<inputs>\n";
  for (const auto& f : inputs) xml += fs::path(f).filename().string() + "\n";
  xml += "</inputs>\n<covariates_file>cov.csv</covariates_file>\n<explanatory_column>t</explanatory_column>\n"
         "<output_dir>out</output_dir>\n" + kRun;
  std::ofstream(dir + "/params.xml") << xml;
  ASSERT_EQ(run(permute(dir + "/params.xml --test group-trend --permutations 9 --output-dir " + dir + "/perm")), 0);
  const json r = json::parse(readFileBytes(dir + "/perm/permutation_test.json"));
  EXPECT_EQ(r.at("test"), "group-trend");
  std::cout << "slope T2 " << r["slope"]["statistic"] << " (null " << r["slope"]["null_min"] << " .. "
            << r["slope"]["null_max"] << "), intercept T2 " << r["intercept"]["statistic"] << " (null "
            << r["intercept"]["null_min"] << " .. " << r["intercept"]["null_max"] << ")\n";
  // T^2 is symmetric in the two groups: the swapped labelling (a <-> b) is exactly as extreme, and
  // a random relabelling may draw the observed one again; no other labelling may reach it
  const double observed = r["slope"]["statistic"].get<double>();
  EXPECT_GE(observed, r["slope"]["null_max"].get<double>());
  int extreme = 0;
  for (int k = 1; k <= 9; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/perm/permutations/perm_%06d.json", k);
    const json pk = json::parse(readFileBytes(dir + name));
    if (pk["statistics"]["slope"].get<double>() >= observed * (1 - 1e-10)) {
      ++extreme;
      const json& labels = pk.at("permutation");
      EXPECT_TRUE(labels == json::array({1, 1, 1, 0, 0, 0}) || labels == json::array({0, 0, 0, 1, 1, 1})) << k << labels;
    }
  }
  EXPECT_EQ(r["slope"]["as_extreme"].get<int>(), extreme);
  EXPECT_LE(r["slope"]["p_value"].get<double>(), 0.2);
  EXPECT_GT(r["intercept"]["p_value"].get<double>(), 0.2);
  EXPECT_EQ(r.at("unpermuted").at("groups"), json::array({"a", "b"}));
  EXPECT_EQ(json::parse(readFileBytes(dir + "/perm/unpermuted/mixed_effects.json")).at("subjects").size(), 6u);
  // the permuted labels are per individual (6), not per shape
  EXPECT_EQ(json::parse(readFileBytes(dir + "/perm/permutations/perm_000003.json")).at("permutation").size(), 6u);
  // no group column: exit 2 naming the file
  std::ofstream(dir + "/cov.csv") << "subject,t\n" + [&] {
    std::string rows;
    for (int i = 0; i < 6; ++i)
      for (int v = 0; v < 3; ++v) rows += "ind" + std::to_string(i) + "," + std::to_string(v) + "\n";
    return rows;
  }();
  EXPECT_EQ(run(permute(dir + "/params.xml --test group-trend --permutations 2 --output-dir " + dir + "/p2 2> " + dir +
                        "/err.txt")),
            2);
  EXPECT_NE(readFileBytes(dir + "/err.txt").find("cov.csv: no group column"), std::string::npos)
      << readFileBytes(dir + "/err.txt");
}

TEST(PermuteTool, BadInputExitsWith2) {
  const RegressionCohort c = regressionCohort("permute-bad");
  auto check = [&](const std::string& args, const std::string& message) {
    const int rc = run(permute(args + " 2> " + c.dir + "/err.txt"));
    const std::string err = readFileBytes(c.dir + "/err.txt");
    EXPECT_EQ(rc, 2) << args << "\n" << err;
    EXPECT_NE(err.find(message), std::string::npos) << err;
  };
  check(c.xml + " --test slope --output-dir " + c.dir + "/x", "--test 'slope' is not a permutation test");
  check(c.xml + " --test regression --permutations 0 --output-dir " + c.dir + "/x", "--permutations must be >= 1, got 0");
  check(c.xml + " --test regression --shard 3/2 --output-dir " + c.dir + "/x", "--shard '3/2': expected i/K");
  check(c.xml + " --test random-effects --output-dir " + c.dir + "/x", "test needs the mixed_effects shape model");
  // more permutations extend a finished run (P is not part of the configuration) ...
  ASSERT_EQ(run(permute(c.xml + " --test regression --permutations 1 --output-dir " + c.dir + "/y")), 0);
  ASSERT_EQ(run(permute(c.xml + " --test regression --permutations 2 --output-dir " + c.dir + "/y")), 0);
  const json timing = json::parse(readFileBytes(c.dir + "/y/permute_timing.json"));
  EXPECT_EQ(timing.at("reused"), 2);
  EXPECT_EQ(timing.at("computed"), 1);
  EXPECT_EQ(json::parse(readFileBytes(c.dir + "/y/permutation_test.json")).at("permutations"), 2);
  // ... but another configuration in the same directory is refused, not mixed in
  check(c.xml + " --test regression --modes 1 --permutations 2 --output-dir " + c.dir + "/y",
        "was written by another configuration");
  check("merge " + c.dir + "/nothing --output-dir " + c.dir + "/z", "not a pssm-permute output directory");
  EXPECT_FALSE(fs::exists(c.dir + "/z"));
}
