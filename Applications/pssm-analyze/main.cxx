// pssm-analyze: PCA, model evaluation, group tests, tables and the HTML report of a cohort's
// world particles (docs/algorithms/pca.md, evaluation.md, group-tests.md, report.md).
#include <filesystem>
#include <optional>

#include "ToolMain.h"
#include "pssm/Analyze/Analysis.h"
#include "pssm/Analyze/AnalyzeParameters.h"
#include "pssm/Analyze/Report.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"

int main(int argc, char** argv) {
  using namespace pssm;
  tool::Tool tool("pssm-analyze",
                  "Shape statistics of a particle cohort: PCA, compactness/generalization/specificity, group tests, "
                  "CSV/JSON tables and an HTML report");
  const ParameterTable& table = analyzeParameterTable();
  tool.addTable(table);
  tool.addParameterFile(false);  // optional only so that --param-docs runs without one
  std::optional<std::string> outputDir;
  bool noReport = false;
  tool.app().add_option("-o,--output-dir", outputDir, "Output directory (overrides <output_dir>)");
  tool.app().add_flag("--no-report", noReport, "Write the tables only (overrides <report>)");
  return tool.main(argc, argv, [&]() -> int {
    if (tool.parameterFile().empty())
      throw InvalidArgument("no analysis file given: pssm-analyze ANALYSIS.xml [--output-dir DIR]");
    Parameters params = parseParameterFile(tool.parameterFile(), table);
    if (outputDir) {
      try {
        params.set("output_dir", std::filesystem::absolute(*outputDir).string());
      } catch (const ParseError& e) {
        throw ParseError("command line", 0, "output_dir", "--output-dir: " + e.issues().front().message);
      }
    }
    if (tool.handleStandardModes(params)) return 0;
    AnalysisSettings settings = analysisSettings(params);
    if (settings.outputDir.empty()) settings.outputDir = std::filesystem::current_path().string();
    const AnalysisResults results = runAnalysis(settings);
    const auto files = writeAnalysisTables(results, settings);
    log::info("wrote " + std::to_string(files.size()) + " tables and particle files to " + settings.outputDir);
    if (params.getBool("report") && !noReport) {
      writeReport(results, settings.outputDir, ReportOptions{});
      log::info("report: " + (std::filesystem::path(settings.outputDir) / "report.html").string());
    }
    return 0;
  });
}
