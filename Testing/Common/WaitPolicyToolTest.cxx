// The tools' OpenMP wait policy (issue 14, item 4): a spawned tool runs with a passive policy
// unless the user set OMP_WAIT_POLICY (or GOMP_SPINCOUNT). Observed through the runtime itself:
// OMP_DISPLAY_ENV=verbose makes libgomp print the policy and spin count it initialized with; the
// tool re-executes itself once to apply the default, so the last block printed is the one in force.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct ToolRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `tool --version` with the given environment assignments (env -u for the policy variables first).
ToolRun runTool(const std::string& tool, const std::string& assignments) {
  const fs::path dir = fs::temp_directory_path() / ("pssm-wait-policy-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = "env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose " + assignments + " " +
                          std::string(PSSM_TOOL_DIR) + "/" + tool + " --version >" + (dir / "out").string() + " 2>" +
                          (dir / "err").string();
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

/// Values of `name = 'value'` in the runtime's display blocks, in order.
std::vector<std::string> displayed(const std::string& err, const std::string& name) {
  std::vector<std::string> v;
  const std::regex re(name + " = '([^']*)'");
  for (auto it = std::sregex_iterator(err.begin(), err.end(), re); it != std::sregex_iterator(); ++it)
    v.push_back((*it)[1].str());
  return v;
}

}  // namespace

class WaitPolicy : public ::testing::TestWithParam<std::string> {};

TEST_P(WaitPolicy, PassiveByDefault) {
  const ToolRun r = runTool(GetParam(), "");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ParticleSSM"), std::string::npos) << r.out;
  const auto policy = displayed(r.err, "OMP_WAIT_POLICY"), spin = displayed(r.err, "GOMP_SPINCOUNT");
  if (policy.empty()) GTEST_SKIP() << "the OpenMP runtime does not print OMP_DISPLAY_ENV (not libgomp)";
  ASSERT_FALSE(spin.empty()) << r.err;
  EXPECT_EQ(policy.back(), "PASSIVE") << r.err;
  EXPECT_EQ(spin.back(), "0") << "the runtime still spins between parallel regions:\n" << r.err;
}

TEST_P(WaitPolicy, TheUsersPolicyWins) {
  const ToolRun r = runTool(GetParam(), "OMP_WAIT_POLICY=ACTIVE");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto policy = displayed(r.err, "OMP_WAIT_POLICY"), spin = displayed(r.err, "GOMP_SPINCOUNT");
  if (policy.empty()) GTEST_SKIP() << "the OpenMP runtime does not print OMP_DISPLAY_ENV (not libgomp)";
  EXPECT_EQ(policy.size(), 1u) << "re-executed although the user set a policy:\n" << r.err;
  EXPECT_EQ(policy.back(), "ACTIVE") << r.err;
  ASSERT_FALSE(spin.empty());
  EXPECT_NE(spin.back(), "0") << r.err;
}

TEST_P(WaitPolicy, TheUsersSpinCountWins) {
  const ToolRun r = runTool(GetParam(), "GOMP_SPINCOUNT=1234");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto spin = displayed(r.err, "GOMP_SPINCOUNT");
  if (spin.empty()) GTEST_SKIP() << "the OpenMP runtime does not print OMP_DISPLAY_ENV (not libgomp)";
  EXPECT_EQ(spin.size(), 1u) << r.err;
  EXPECT_EQ(spin.back(), "1234") << r.err;
}

INSTANTIATE_TEST_SUITE_P(Tools, WaitPolicy, ::testing::Values("pssm-optimize", "pssm-groom", "pssm-permute"));
