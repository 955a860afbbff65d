#include "pssm/Common/Logger.h"

#include <cstdio>

namespace pssm {

static void stderrSink(LogLevel level, const std::string& m) {
  static const char* names[] = {"error", "warning", "info", "debug"};
  std::fprintf(stderr, "[%s] %s\n", names[static_cast<int>(level)], m.c_str());
  std::fflush(stderr);
}

Logger::Logger() : sink_(stderrSink) {}

Logger& Logger::instance() {
  static Logger logger;
  return logger;
}

void Logger::setLevel(LogLevel level) { level_ = level; }

void Logger::setVerbosity(int verbosity) {
  if (verbosity < 0) verbosity = 0;
  if (verbosity > 3) verbosity = 3;
  level_ = static_cast<LogLevel>(verbosity);
}

void Logger::setSink(Sink sink) {
  std::lock_guard<std::mutex> lock(mutex_);
  sink_ = sink ? std::move(sink) : Sink(stderrSink);
}

void Logger::log(LogLevel level, const std::string& message) {
  if (!enabled(level)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  sink_(level, message);
}

namespace log {
void error(const std::string& m) { Logger::instance().log(LogLevel::Error, m); }
void warning(const std::string& m) { Logger::instance().log(LogLevel::Warning, m); }
void info(const std::string& m) { Logger::instance().log(LogLevel::Info, m); }
void debug(const std::string& m) { Logger::instance().log(LogLevel::Debug, m); }
}  // namespace log

ScopedLogCapture::ScopedLogCapture(LogLevel level) : previous_(Logger::instance().level()) {
  Logger::instance().setLevel(level);
  Logger::instance().setSink([this](LogLevel l, const std::string& m) {
    static const char* names[] = {"error", "warning", "info", "debug"};
    text_ += std::string("[") + names[static_cast<int>(l)] + "] " + m + "\n";
  });
}

ScopedLogCapture::~ScopedLogCapture() {
  Logger::instance().setSink(nullptr);
  Logger::instance().setLevel(previous_);
}

}  // namespace pssm
