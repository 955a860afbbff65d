// Every file in parser/ is a bad parameter file with its expected error in a comment:
//   expect-line: N       the line the (first) problem is reported at
//   expect: TEXT         a fragment of the message
//   expect-issues: K     (optional) how many problems the file holds
// Each must fail with a ParseError naming the file and that line.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "pssm/IO/Parameters.h"

namespace fs = std::filesystem;

namespace pssm {

namespace {

const fs::path kCorpus = fs::path(PSSM_SOURCE_DIR) / "Testing" / "BadParameters" / "parser";

// An optimizer-like stage: the tags the corpus files get wrong.
const ParameterTable& corpusTable() {
  static const ParameterTable t = [] {
    ParameterTable t("corpus", "Parameter table of the bad-parameter corpus test.");
    t.add("domains_per_shape", ParamType::Int, "1", "").atLeast(1);
    t.addNoDefault("number_of_particles", ParamType::IntList, "").requiredTag().atLeast(1);
    t.add("iterations_per_split", ParamType::Int, "1000", "").atLeast(0);
    t.add("optimization_iterations", ParamType::Int, "2000", "").atLeast(0);
    t.add("starting_regularization", ParamType::Double, "1000", "").atLeast(0);
    t.add("ending_regularization", ParamType::Double, "1", "").atLeast(0);
    t.add("relative_weighting", ParamType::Double, "1", "").atLeast(0);
    t.add("procrustes_scaling", ParamType::Bool, "1", "");
    t.add("use_normals", ParamType::BoolList, "", "");
    t.add("inputs", ParamType::PathList, "", "").input();
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const size_t n = p.getIntList("number_of_particles").size();
      if (int(n) != p.getInt("domains_per_shape"))
        issues.push_back(p.issue("number_of_particles", "tag <number_of_particles> has " + std::to_string(n) +
                                                            " values but <domains_per_shape> is " +
                                                            std::to_string(p.getInt("domains_per_shape"))));
    });
    return t;
  }();
  return t;
}

struct Expectation {
  int line = -1;
  int issues = -1;
  std::string fragment;
};

// The text after "key:" up to the end of its line (or a closing "-->"), trimmed; "" when absent.
std::string field(const std::string& text, const std::string& key) {
  const size_t at = text.find(key + ":");
  if (at == std::string::npos) return "";
  const size_t begin = text.find_first_not_of(" \t", at + key.size() + 1);
  size_t end = std::min(text.find('\n', begin), text.find("-->", begin));
  if (end == std::string::npos) end = text.size();
  std::string v = text.substr(begin, end - begin);
  return v.substr(0, v.find_last_not_of(" \t\r") + 1);
}

Expectation readExpectation(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  Expectation x;
  const std::string line = field(text, "expect-line"), issues = field(text, "expect-issues");
  if (!line.empty()) x.line = std::stoi(line);
  if (!issues.empty()) x.issues = std::stoi(issues);
  x.fragment = field(text, "expect");
  return x;
}

std::vector<std::string> corpusFiles() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kCorpus))
    if (e.path().extension() == ".xml") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

class BadParameterFile : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST(BadParameterCorpus, HasAtLeastFifteenFilesEachWithAnExpectation) {
  const auto files = corpusFiles();
  EXPECT_GE(files.size(), 15u);
  for (const auto& f : files) {
    Expectation x = readExpectation(kCorpus / f);
    EXPECT_GT(x.line, 0) << f;
    EXPECT_FALSE(x.fragment.empty()) << f;
  }
}

TEST_P(BadParameterFile, FailsNamingFileLineAndProblem) {
  const fs::path file = kCorpus / GetParam();
  const Expectation x = readExpectation(file);
  try {
    parseParameterFile(file.string(), corpusTable());
    FAIL() << file << " was accepted";
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.line(), x.line) << what;
    EXPECT_EQ(what.rfind(file.string() + ":" + std::to_string(x.line) + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(x.fragment), std::string::npos) << "expected '" << x.fragment << "' in\n" << what;
    for (const auto& issue : e.issues()) {
      EXPECT_EQ(issue.file, file.string());
      EXPECT_GT(issue.line, 0) << issue.format();
    }
    if (x.issues >= 0) {
      EXPECT_EQ(int(e.issues().size()), x.issues) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadParameterFile, ::testing::ValuesIn(corpusFiles()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return fs::path(info.param).stem().string();
                         });

}  // namespace pssm
