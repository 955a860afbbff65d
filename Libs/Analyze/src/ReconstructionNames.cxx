#include "pssm/Analyze/ReconstructionNames.h"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace pssm {

std::string safeName(const std::string& s) {
  std::string o;
  for (char c : s)
    o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return o.empty() ? "_" : o;
}

std::string modeArrayName(int mode) { return "mode" + std::to_string(mode + 1); }

std::string modeSampleFileStem(int mode, double sigma) {
  if (sigma == 0.0) return modeArrayName(mode) + "_mean";
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::abs(sigma));
  return modeArrayName(mode) + (sigma > 0 ? "_plus" : "_minus") + b + "sd";
}

std::string comparisonArrayName(const GroupComparison& c) {
  return safeName(c.groupA) + "_vs_" + safeName(c.groupB);
}

}  // namespace pssm
