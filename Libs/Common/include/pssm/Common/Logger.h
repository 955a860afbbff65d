#pragma once
// One logger for the whole library. Messages go to an injectable sink (stderr by default);
// the library never writes to stdout.
#include <atomic>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>

namespace pssm {

enum class LogLevel { Error = 0, Warning = 1, Info = 2, Debug = 3 };

class Logger {
public:
  using Sink = std::function<void(LogLevel, const std::string&)>;

  /// The process-wide logger.
  static Logger& instance();

  /// Messages above this level are dropped. Verbosity 0 = errors only ... 3 = debug.
  void setLevel(LogLevel level);
  LogLevel level() const { return level_.load(); }
  void setVerbosity(int verbosity);
  /// Replace the sink (nullptr restores the stderr sink). Thread-safe.
  void setSink(Sink sink);
  bool enabled(LogLevel l) const { return static_cast<int>(l) <= static_cast<int>(level_.load()); }
  void log(LogLevel level, const std::string& message);

private:
  Logger();
  std::atomic<LogLevel> level_{LogLevel::Warning};
  Sink sink_;
  std::mutex mutex_;
};

namespace log {
void error(const std::string& m);
void warning(const std::string& m);
void info(const std::string& m);
void debug(const std::string& m);
}  // namespace log

/// Captures log messages for the lifetime of the object (tests, GUIs).
class ScopedLogCapture {
public:
  explicit ScopedLogCapture(LogLevel level = LogLevel::Debug);
  ~ScopedLogCapture();
  const std::string& text() const { return text_; }

private:
  std::string text_;
  LogLevel previous_;
};

}  // namespace pssm
