// The command-line frame every executable uses: exit codes, error format, --validate,
// --dump-params, --threads, --help/--version.
#include "ToolMain.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "TempDir.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Threads.h"

namespace pssm {

using test::OutputCapture;
using test::TempDir;

namespace {

const ParameterTable& toolTable() {
  static const ParameterTable t = [] {
    ParameterTable t("tooltest", "A stage for the tool-frame tests.");
    t.add("iterations", ParamType::Int, "10", "Iterations.").atLeast(0);
    t.add("inputs", ParamType::PathList, "", "Input files.").input();
    return t;
  }();
  return t;
}

struct Result {
  int code = -1;
  std::string out, err;
  bool bodyRan = false;
  int iterations = -1;
};

// Runs a Tool whose body loads the parameters and then calls `work`.
Result runTool(const TempDir& dir, std::vector<std::string> args, const std::function<void()>& work = [] {}) {
  tool::Tool t("pssm-test", "Tool-frame test.");
  t.addTable(toolTable());
  t.addParameterFile(false);
  args.insert(args.begin(), "pssm-test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  Result r;
  OutputCapture out(stdout, dir.file("stdout.txt"));
  OutputCapture err(stderr, dir.file("stderr.txt"));
  r.code = t.main(int(argv.size()), argv.data(), [&]() -> int {
    auto params = t.load(toolTable());
    if (!params) return 0;
    r.bodyRan = true;
    r.iterations = params->getInt("iterations");
    work();
    return 0;
  });
  r.err = err.finish();
  r.out = out.finish();
  return r;
}

}  // namespace

TEST(ToolMain, RunsBodyWithParameters) {
  TempDir dir;
  const std::string p = dir.write("p.xml", "<iterations>7</iterations>\n");
  Result r = runTool(dir, {p});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.bodyRan);
  EXPECT_EQ(r.iterations, 7);
  EXPECT_EQ(r.out, "");  // nothing on stdout unless asked for
}

TEST(ToolMain, BadParameterFileExitsTwoNamingEveryProblem) {
  TempDir dir;
  const std::string p = dir.write("p.xml", "<iterations>1.5</iterations>\n<iteration_count>3</iteration_count>\n");
  Result r = runTool(dir, {p});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(r.bodyRan);
  EXPECT_EQ(r.err, "pssm-test: error: " + p + ":1: tag <iterations> expects an integer, got '1.5'\n" +
                       "pssm-test: error: " + p + ":2: unknown tag <iteration_count>\n");
}

TEST(ToolMain, MissingInputExitsTwo) {
  TempDir dir;
  const std::string p = dir.write("p.xml", "<inputs>gone.nrrd</inputs>\n");
  Result r = runTool(dir, {p, "--validate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(p + ":1: tag <inputs>: input file '" + dir.file("gone.nrrd") + "' does not exist"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(ToolMain, MissingParameterFileExitsTwo) {
  TempDir dir;
  Result r = runTool(dir, {dir.file("nope.xml")});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "pssm-test: error: " + dir.file("nope.xml") + ": parameter file does not exist\n");
}

TEST(ToolMain, ValidatePrintsResolvedParametersAndDoesNoWork) {
  TempDir dir;
  dir.write("a.nrrd", "x");
  const std::string p = dir.write("p.xml", "<iterations>3</iterations>\n<inputs>a.nrrd</inputs>\n");
  Result r = runTool(dir, {p, "--validate"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(r.bodyRan);
  EXPECT_NE(r.out.find("<iterations>3</iterations>"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(dir.file("a.nrrd")), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(p + " is valid"), std::string::npos);
  // what --validate prints is itself a valid parameter file with the same values
  Parameters back = parseParameterText(r.out, dir.file("printed.xml"), toolTable());
  EXPECT_EQ(back.getInt("iterations"), 3);
  EXPECT_EQ(back.getPathList("inputs"), std::vector<std::string>{dir.file("a.nrrd")});
}

TEST(ToolMain, DumpParamsWritesAFileThatReadsBack) {
  TempDir dir;
  const std::string p = dir.write("p.xml", "<iterations>12</iterations>\n");
  Result r = runTool(dir, {p, "--dump-params", dir.file("dump.xml")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(r.bodyRan);
  Result again = runTool(dir, {dir.file("dump.xml")});
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.iterations, 12);
}

TEST(ToolMain, ExceptionsMapToExitCodes) {
  TempDir dir;
  EXPECT_EQ(runTool(dir, {}, [] { throw NumericalError("singular matrix"); }).code, 1);
  EXPECT_EQ(runTool(dir, {}, [] { throw std::runtime_error("boom"); }).code, 1);
  EXPECT_EQ(runTool(dir, {}, [] { throw InvalidArgument("bad mesh"); }).code, 2);
  EXPECT_EQ(runTool(dir, {}, [] { throw IOError("x.nrrd: cannot read"); }).code, 2);
  Result r = runTool(dir, {}, [] { throw NumericalError("diverged\nat iteration 3"); });
  EXPECT_EQ(r.err, "pssm-test: error: diverged\npssm-test: error: at iteration 3\n");
}

TEST(ToolMain, UsageErrorsExitTwo) {
  TempDir dir;
  Result unknown = runTool(dir, {"--no-such-option"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("Run 'pssm-test --help' for usage."), std::string::npos) << unknown.err;
  EXPECT_FALSE(unknown.bodyRan);
  EXPECT_EQ(runTool(dir, {"--threads", "-3"}).code, 2);
  EXPECT_EQ(runTool(dir, {"--verbosity", "7"}).code, 2);
}

TEST(ToolMain, HelpAndVersionExitZero) {
  TempDir dir;
  Result h = runTool(dir, {"--help"});
  EXPECT_EQ(h.code, 0);
  EXPECT_FALSE(h.bodyRan);
  for (const char* opt : {"--threads", "--validate", "--dump-params", "--verbosity"})
    EXPECT_NE(h.out.find(opt), std::string::npos) << opt;
  Result v = runTool(dir, {"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("pssm-test (ParticleSSM) ", 0), 0u) << v.out;
}

TEST(ToolMain, ThreadsOptionSetsTheThreadCount) {
  TempDir dir;
  int seen = 0;
  runTool(dir, {"--threads", "2"}, [&] { seen = threadCount(); });
  EXPECT_EQ(seen, 2);
  runTool(dir, {}, [&] { seen = threadCount(); });
  EXPECT_EQ(seen, hardwareThreads());
}

TEST(ToolMain, ParamDocsWritesTheTableReference) {
  TempDir dir;
  Result r = runTool(dir, {"--param-docs", dir.file("docs")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(r.bodyRan);
  EXPECT_EQ(test::readAll(dir.file("docs/tooltest.md")), toolTable().markdown());
}

// Issue 15: --threads 100000 segfaulted inside OpenMP's runtime.
TEST(ToolMain, ThreadsAboveTheLimitAreAUsageError) {
  TempDir dir;
  Result r = runTool(dir, {"--threads", "100000"});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(r.bodyRan);
  EXPECT_NE(r.err.find("pssm-test: error: --threads: Value 100000 not in range 0 to " + std::to_string(kMaxThreadCount)),
            std::string::npos)
      << r.err;
  EXPECT_EQ(runTool(dir, {"--threads", std::to_string(kMaxThreadCount + 1)}).code, 2);
  int seen = 0;
  EXPECT_EQ(runTool(dir, {"--threads", "64"}, [&] { seen = threadCount(); }).code, 0);
  EXPECT_EQ(seen, 64);
  setThreadCount(0);
}

// Issue 15: --dump-params onto the parameter file or an input replaced it.
TEST(ToolMain, DumpParamsNeverOverwritesTheParameterFileOrAnInput) {
  TempDir dir;
  dir.write("a.nrrd", "image");
  const std::string xml = "<iterations>3</iterations>\n<inputs>a.nrrd</inputs>\n";
  const std::string p = dir.write("p.xml", xml);
  Result self = runTool(dir, {p, "--dump-params", p});
  EXPECT_EQ(self.code, 2);
  EXPECT_EQ(self.err, "pssm-test: error: output --dump-params '" + p + "' would overwrite input parameter file '" + p + "'\n");
  Result input = runTool(dir, {p, "--dump-params", dir.file("a.nrrd")});
  EXPECT_EQ(input.code, 2);
  EXPECT_EQ(input.err, "pssm-test: error: output --dump-params '" + dir.file("a.nrrd") + "' would overwrite input tag <inputs> '" +
                           dir.file("a.nrrd") + "'\n");
  EXPECT_EQ(test::readAll(p), xml);
  EXPECT_EQ(test::readAll(dir.file("a.nrrd")), "image");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.nrrd", "p.xml", "stderr.txt", "stdout.txt"}));
}

}  // namespace pssm
