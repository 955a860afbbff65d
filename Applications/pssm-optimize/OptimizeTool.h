#pragma once
// The frame shared by pssm-optimize and pssm-initialize (they differ only in the schedule).
#include <string>

#include "ToolMain.h"
#include "pssm/Common/Logger.h"
#include "pssm/Optimize/OptimizeParameters.h"
#include "pssm/Optimize/OptimizeRun.h"

namespace pssm::tool {

inline int optimizeToolMain(int argc, char** argv, const std::string& name, const std::string& summary,
                            bool initializeOnly) {
  Tool tool(name, summary);
  tool.addParameterFile(true);
  bool resume = false;
  tool.app().add_flag("--resume", resume,
                      "Continue from <output_dir>/checkpoint.bin (ends in the same files as an uninterrupted run)");
  tool.addTable(optimizeParameterTable());
  return tool.main(argc, argv, [&]() {
    auto params = tool.load(optimizeParameterTable());
    if (!params) return 0;
    const OptimizeSettings settings = optimizeSettingsFrom(*params);
    RunOptions options;
    options.initializeOnly = initializeOnly;
    options.resume = resume;
    options.showProgress = tool.verbosity() > 0;
    const RunSummary s = runOptimization(settings, *params, options);
    log::info(name + ": " + std::to_string(s.shapes) + " shapes, " + std::to_string(s.totalIterations) +
              " iterations; particles written to " + settings.outputDir);
    return 0;
  });
}

}  // namespace pssm::tool
