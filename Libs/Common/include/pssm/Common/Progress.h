#pragma once
// Progress reporting for long work: a redrawn bar on a terminal, periodic plain lines
// otherwise (logs, CI), nothing at verbosity 0. Writes to stderr, never stdout.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace pssm {

class Progress {
public:
  enum class Style { Auto, Bar, Lines, Silent };

  /// @param task  short name shown before the bar ("optimize", "groom")
  /// @param total number of steps (0 = unknown)
  Progress(std::string task, std::size_t total, Style style = Style::Auto);
  ~Progress();

  /// Advance to `done` steps; `detail` is shown after the counter (e.g. "energy 1.23").
  void update(std::size_t done, const std::string& detail = "");
  void increment(const std::string& detail = "");
  void finish(const std::string& detail = "");

  /// Global default: verbosity 0 makes every Auto progress silent.
  static void setVerbosity(int verbosity);
  /// Seconds between plain lines when not on a terminal (default 10).
  static void setLineInterval(double seconds);

private:
  void draw(bool final);
  std::string task_;
  std::size_t total_, done_ = 0;
  Style style_;
  std::string detail_;
  std::chrono::steady_clock::time_point start_, last_;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace pssm
