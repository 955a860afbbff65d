#pragma once
// The parameter tags of the geodesic distance-to-landmark and per-vertex scalar features (issue 13;
// internal to Optimize): their table entries, their cross checks (file:line issues) and the
// settings they resolve to. docs/algorithms/landmark-features.md.
#include <vector>

#include "pssm/IO/ParameterTable.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Optimize/OptimizeParameters.h"

namespace pssm {

void addSurfaceFeatureTags(ParameterTable& t);
void checkSurfaceFeatures(const Parameters& p, std::vector<ParseIssue>& out);
SurfaceFeatureSettings surfaceFeatureSettingsFrom(const Parameters& p);

}  // namespace pssm
