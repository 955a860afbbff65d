#include "pssm/Common/Progress.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>

namespace pssm {

static std::atomic<int> g_verbosity{1};
static std::atomic<double> g_interval{10.0};

void Progress::setVerbosity(int v) { g_verbosity = v; }
void Progress::setLineInterval(double s) { g_interval = s; }

Progress::Progress(std::string task, std::size_t total, Style style)
    : task_(std::move(task)), total_(total), style_(style) {
  if (style_ == Style::Auto) {
    if (g_verbosity <= 0)
      style_ = Style::Silent;
    else
      style_ = isatty(fileno(stderr)) ? Style::Bar : Style::Lines;
  }
  start_ = last_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(std::size_t done, const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  detail_ = detail;
  draw(false);
}

void Progress::increment(const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  detail_ = detail;
  draw(false);
}

void Progress::finish(const std::string& detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!detail.empty()) detail_ = detail;
  draw(true);
}

void Progress::draw(bool final) {
  if (style_ == Style::Silent) return;
  auto now = std::chrono::steady_clock::now();
  double sinceLast = std::chrono::duration<double>(now - last_).count();
  double elapsed = std::chrono::duration<double>(now - start_).count();
  if (style_ == Style::Bar) {
    if (!final && sinceLast < 0.1) return;
    last_ = now;
    const int width = 30;
    double frac = total_ ? double(done_) / double(total_) : 0.0;
    int filled = static_cast<int>(frac * width);
    std::string bar(filled, '#');
    bar += std::string(width - filled, '.');
    std::fprintf(stderr, "\r%s [%s] %zu/%zu %.1fs %s\x1b[K", task_.c_str(), bar.c_str(), done_, total_, elapsed,
                 detail_.c_str());
    if (final) std::fprintf(stderr, "\n");
  } else {
    if (!final && sinceLast < g_interval) return;
    last_ = now;
    std::fprintf(stderr, "%s: %zu/%zu (%.1fs)%s%s\n", task_.c_str(), done_, total_, elapsed,
                 detail_.empty() ? "" : " ", detail_.c_str());
  }
  std::fflush(stderr);
}

}  // namespace pssm
