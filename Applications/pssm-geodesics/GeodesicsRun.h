#pragma once
#include <string>

#include "GeodesicsParameters.h"

namespace pssm::geodesics {

/// Before any work (and in --validate): no output may overwrite an input or the parameter file
/// or be a non-regular file, and the mesh file's structure is checked (MeshIO's checkMeshFile).
void checkFiles(const RunOptions& options, const std::string& parameterFile);

/// Read the mesh and sources, solve, write the outputs (atomically). Returns the exit code.
int run(const RunOptions& options);

}  // namespace pssm::geodesics
