#pragma once
// The "geodesics" parameter table of pssm-geodesics and the options it resolves to.
#include <string>
#include <vector>

#include "pssm/IO/Parameters.h"
#include "pssm/Mesh/MeshFIM.h"

namespace pssm::geodesics {

const ParameterTable& geodesicsParameterTable();

struct RunOptions {
  std::string mode;  ///< "distance" or "landmarks"
  std::string mesh, output, csv, landmarks, sourcePoints, curvePoints, speedArray, arrayName;
  std::vector<int> sourceVertices, curveVertices;
  bool repair = true;
  FimOptions fim;
};

/// Resolve and cross-check (throws ParseError naming the tag, InvalidArgument for a missing mesh).
RunOptions runOptions(const Parameters& params);

}  // namespace pssm::geodesics
