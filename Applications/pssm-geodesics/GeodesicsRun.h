#pragma once
#include "GeodesicsParameters.h"

namespace pssm::geodesics {

/// Read the mesh and sources, solve, write the outputs (atomically). Returns the exit code.
int run(const RunOptions& options);

}  // namespace pssm::geodesics
