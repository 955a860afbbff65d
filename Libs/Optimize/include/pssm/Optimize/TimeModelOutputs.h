#pragma once
// Output files of a fitted time model (docs/algorithms/time-models.md, "Outputs"): the
// reference's slope / intercept files (notes §2.4, §5.3; mixed effects also sloperand and
// interceptrand) and regression.json / mixed_effects.json, all in world units. Written by
// pssm-optimize after a time-model phase, and by pssm-analyze for the mixed-effects fit of given
// particles.
#include <string>
#include <vector>

#include "pssm/Optimize/Schedule.h"

namespace pssm {

struct TimeModelOutputInfo {
  std::string outputDir;
  std::string pointsPrefix;                 ///< <output_points_prefix> ("" : files named slope, intercept, ...)
  std::vector<std::string> shapeNames;      ///< one per shape (its first domain's input stem)
  std::vector<int> particlesPerDomain;      ///< per domain type
  int dimension = 3;
  double unit = 1.0;                        ///< world length per shape-space unit (Schedule::shapeSpaceUnit)
};

/// Write the model's files; returns their paths (slope, intercept[, sloperand, interceptrand], json).
/// InvalidArgument for a model without outputs (the mean).
std::vector<std::string> writeTimeModelOutputs(const FittedShapeModel& fit, const TimeModelOutputInfo& info);

}  // namespace pssm
