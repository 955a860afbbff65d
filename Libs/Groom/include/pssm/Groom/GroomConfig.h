#pragma once
// Building a grooming run from files:
//  * the native groom XML: <groom> with the job tags (table "groom") and <steps> listing the steps in
//    order, each an element holding its own parameters, e.g. <steps><isolate/><blur><sigma>auto</sigma></blur></steps>;
//  * the reference system's v1.4 groom files, unchanged, with the tool list given separately (command line).
#include <string>
#include <vector>

#include "pssm/Groom/Pipeline.h"
#include "pssm/IO/ParameterTable.h"

namespace pssm::groom {

struct GroomSetup {
  Pipeline pipeline;
  GroomJob job;
  int verbose = -1;  ///< v1.4 <verbose> when given, else -1
};

/// Job tags of the native format.
const ParameterTable& groomTable();
/// Tags of the v1.4 groom files.
const ParameterTable& groomV14Table();
/// The v1.4 tool names ParticleSSM runs, in the order of the reference README.
const std::vector<std::string>& v14Tools();

/// True when `path` holds a native groom file (root element <groom> with a <steps> child).
bool isNativeGroomFile(const std::string& path);
/// Throws ParseError (file and line of each problem), IOError when the file cannot be read.
GroomSetup loadNativeGroom(const std::string& path);
/// `tools`: v1.4 tool names in command-line order.
GroomSetup loadV14Groom(const std::string& path, const std::vector<std::string>& tools);

}  // namespace pssm::groom
