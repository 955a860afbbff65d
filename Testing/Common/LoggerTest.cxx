#include "pssm/Common/Logger.h"

#include <gtest/gtest.h>

#include <thread>
#include <utility>
#include <vector>

namespace pssm {

namespace {
// Restores the process-wide logger after each test.
class LoggerTest : public ::testing::Test {
protected:
  void SetUp() override { previous_ = Logger::instance().level(); }
  void TearDown() override {
    Logger::instance().setSink(nullptr);
    Logger::instance().setLevel(previous_);
  }
  LogLevel previous_ = LogLevel::Warning;
};
}  // namespace

TEST_F(LoggerTest, InjectedSinkReceivesLevelAndMessage) {
  std::vector<std::pair<LogLevel, std::string>> got;
  Logger::instance().setLevel(LogLevel::Debug);
  Logger::instance().setSink([&](LogLevel l, const std::string& m) { got.emplace_back(l, m); });
  log::error("e");
  log::warning("w");
  log::info("i");
  log::debug("d");
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0], std::make_pair(LogLevel::Error, std::string("e")));
  EXPECT_EQ(got[1], std::make_pair(LogLevel::Warning, std::string("w")));
  EXPECT_EQ(got[2], std::make_pair(LogLevel::Info, std::string("i")));
  EXPECT_EQ(got[3], std::make_pair(LogLevel::Debug, std::string("d")));
}

TEST_F(LoggerTest, LevelFiltersMessages) {
  std::vector<LogLevel> got;
  Logger::instance().setSink([&](LogLevel l, const std::string&) { got.push_back(l); });
  Logger::instance().setLevel(LogLevel::Warning);
  log::error("e");
  log::warning("w");
  log::info("i");
  log::debug("d");
  EXPECT_EQ(got, (std::vector<LogLevel>{LogLevel::Error, LogLevel::Warning}));
  EXPECT_TRUE(Logger::instance().enabled(LogLevel::Warning));
  EXPECT_FALSE(Logger::instance().enabled(LogLevel::Info));
}

TEST_F(LoggerTest, VerbosityMapsToLevelsAndClamps) {
  Logger& L = Logger::instance();
  L.setVerbosity(0);
  EXPECT_EQ(L.level(), LogLevel::Error);
  L.setVerbosity(2);
  EXPECT_EQ(L.level(), LogLevel::Info);
  L.setVerbosity(3);
  EXPECT_EQ(L.level(), LogLevel::Debug);
  L.setVerbosity(-4);
  EXPECT_EQ(L.level(), LogLevel::Error);
  L.setVerbosity(99);
  EXPECT_EQ(L.level(), LogLevel::Debug);
}

TEST_F(LoggerTest, ScopedCaptureFormatsAndRestores) {
  Logger::instance().setLevel(LogLevel::Error);
  {
    ScopedLogCapture cap(LogLevel::Info);
    log::info("hello");
    log::debug("hidden");
    log::warning("careful");
    EXPECT_EQ(cap.text(), "[info] hello\n[warning] careful\n");
  }
  EXPECT_EQ(Logger::instance().level(), LogLevel::Error);
}

TEST_F(LoggerTest, ConcurrentMessagesAreAllDelivered) {
  std::size_t count = 0;  // the logger serialises sink calls, so no lock is needed here
  Logger::instance().setLevel(LogLevel::Info);
  Logger::instance().setSink([&](LogLevel, const std::string&) { ++count; });
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([] {
      for (int i = 0; i < 500; ++i) log::info("x");
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(count, 2000u);
}

}  // namespace pssm
