#pragma once
// File and array names shared by the reconstruction outputs and the report (one place, so the
// report's links always match what was written).
#include <string>

#include "pssm/Analyze/AnalysisResults.h"

namespace pssm {

/// Letters, digits, '-' and '_' kept; anything else becomes '_' (empty -> "_").
std::string safeName(const std::string& s);
/// "mode1" for mode index 0.
std::string modeArrayName(int mode);
/// "mode1_plus2sd", "mode2_minus1.5sd", "mode1_mean" (sigma 0).
std::string modeSampleFileStem(int mode, double sigma);
/// "<A>_vs_<B>" with safe group names.
std::string comparisonArrayName(const GroupComparison& c);

}  // namespace pssm
