#include "pssm/Common/Memory.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

std::uint64_t availableMemoryBytes() {
  std::uint64_t bytes = 0;
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::uint64_t kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") {
      bytes = kb * 1024;
      break;
    }
  }
  if (const char* cap = std::getenv("PSSM_MEMORY_LIMIT")) {
    std::uint64_t limit = 0;
    const char* end = cap + std::strlen(cap);
    auto r = std::from_chars(cap, end, limit);
    if (r.ec == std::errc() && r.ptr == end && (bytes == 0 || limit < bytes)) bytes = limit;
  }
  return bytes;
}

std::string formatBytes(double bytes) {
  const char* units[] = {"bytes", "KB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

void ensureMemoryFits(double bytes, const std::string& subject) {
  const std::uint64_t available = availableMemoryBytes();
  if (available == 0) return;
  if (!(bytes <= double(available)))
    throw InvalidArgument(subject + ": needs about " + formatBytes(bytes) + " of memory but " +
                          formatBytes(double(available)) + " is available");
}

}  // namespace pssm
