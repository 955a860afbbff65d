#include "pssm/Common/Progress.h"

#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TempDir.h"

namespace pssm {

namespace {
// stderr redirected into a file: not a terminal, which is the case the plain-line style is for.
class StderrCapture : public test::OutputCapture {
public:
  explicit StderrCapture(std::string path) : OutputCapture(stderr, std::move(path)) {}
};

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

class ProgressTest : public ::testing::Test {
protected:
  void TearDown() override {
    Progress::setVerbosity(1);
    Progress::setLineInterval(10.0);
  }
};
}  // namespace

TEST_F(ProgressTest, PlainLinesWhenNotATerminal) {
  test::TempDir dir;
  Progress::setVerbosity(1);
  Progress::setLineInterval(0.0);  // a line for every update
  StderrCapture cap(dir.file("stderr.txt"));
  {
    Progress p("optimize", 3);
    p.increment("energy 2");
    p.increment("energy 1");
    p.increment();
    p.finish("done");
  }
  const std::string out = cap.finish();
  EXPECT_EQ(out.find('\r'), std::string::npos) << "no bar redraws in a file";
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << "no terminal escapes in a file";
  auto ls = lines(out);
  ASSERT_EQ(ls.size(), 4u) << out;
  EXPECT_EQ(ls[0].rfind("optimize: 1/3 (", 0), 0u) << ls[0];
  EXPECT_NE(ls[0].find(") energy 2"), std::string::npos) << ls[0];
  EXPECT_EQ(ls[2].rfind("optimize: 3/3 (", 0), 0u) << ls[2];
  EXPECT_EQ(ls[3].rfind("optimize: 3/3 (", 0), 0u) << ls[3];
  EXPECT_NE(ls[3].find(") done"), std::string::npos) << ls[3];
}

TEST_F(ProgressTest, LinesAreThrottledByTheInterval) {
  test::TempDir dir;
  Progress::setVerbosity(1);
  Progress::setLineInterval(3600.0);
  StderrCapture cap(dir.file("stderr.txt"));
  {
    Progress p("groom", 100);
    for (int i = 0; i < 100; ++i) p.increment();
  }  // the destructor finishes: exactly one final line
  auto ls = lines(cap.finish());
  ASSERT_EQ(ls.size(), 1u);
  EXPECT_EQ(ls[0].rfind("groom: 100/100 (", 0), 0u) << ls[0];
}

TEST_F(ProgressTest, SilentAtVerbosityZero) {
  test::TempDir dir;
  Progress::setVerbosity(0);
  Progress::setLineInterval(0.0);
  StderrCapture cap(dir.file("stderr.txt"));
  {
    Progress p("optimize", 5);
    for (int i = 0; i < 5; ++i) p.increment("x");
    p.finish("done");
  }
  EXPECT_EQ(cap.finish(), "");
}

TEST_F(ProgressTest, ExplicitBarStyleRedrawsOneLine) {
  test::TempDir dir;
  StderrCapture cap(dir.file("stderr.txt"));
  {
    Progress p("split", 4, Progress::Style::Bar);
    p.update(2);
    p.finish();
  }
  const std::string out = cap.finish();
  EXPECT_EQ(out.front(), '\r');
  // the update right after construction is throttled; finish() draws the state reached
  EXPECT_NE(out.find("split [" + std::string(15, '#') + std::string(15, '.') + "] 2/4"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(lines(out).size(), 1u);
}

}  // namespace pssm
