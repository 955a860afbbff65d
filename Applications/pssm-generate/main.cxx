// pssm-generate: synthetic cohorts (segmentations, ground-truth correspondences, parameter CSV).
#include <filesystem>
#include <optional>
#include <sstream>

#include "ToolMain.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Generate/GenerateParameters.h"

int main(int argc, char** argv) {
  using namespace pssm;
  tool::Tool tool("pssm-generate", "Generate a synthetic shape cohort (see docs/algorithms/synthetic-cohorts.md)");
  const ParameterTable& table = generate::generateParameterTable();
  tool.addTable(table);
  tool.addParameterFile(false);
  std::optional<std::string> outputDir, family;
  std::optional<int> seed, count;
  bool force = false;
  tool.app().add_option("-o,--output-dir", outputDir, "Output directory (overrides <output_dir>)");
  tool.app().add_option("--family", family, "Shape family (overrides <family>)");
  tool.app().add_option("--seed", seed, "Random seed (overrides <seed>)");
  tool.app().add_option("--count", count, "Number of shapes or individuals (overrides <count>)");
  tool.app().add_flag("--force", force, "Overwrite existing output files");
  return tool.main(argc, argv, [&]() -> int {
    Parameters params = tool.parameterFile().empty() ? Parameters(table)
                                                     : parseParameterFile(tool.parameterFile(), table);
    auto override = [&](const std::string& key, const std::string& flag, const std::string& value) {
      try {
        params.set(key, value);
      } catch (const ParseError& e) {
        throw ParseError("command line", 0, key, flag + ": " + e.issues().front().message);
      }
    };
    if (outputDir) override("output_dir", "--output-dir", std::filesystem::absolute(*outputDir).string());
    if (family) override("family", "--family", *family);
    if (seed) override("seed", "--seed", std::to_string(*seed));
    if (count) override("count", "--count", std::to_string(*count));
    std::vector<ParseIssue> issues;
    params.validate(issues, {});
    if (!issues.empty()) throw ParseError(issues);
    // drawing is cheap: --validate also catches shapes that the drawn parameters make invalid
    const generate::Cohort cohort = generate::drawCohort(generate::generateOptions(params));
    if (tool.handleStandardModes(params)) return 0;
    generate::WriteOptions w = generate::writeOptions(params);
    if (w.outputDir.empty()) throw InvalidArgument("no output directory: give --output-dir DIR or <output_dir>");
    w.force = force;
    // the cohort's own copy of its parameters leaves out where it was written, so that two runs
    // that differ only in --output-dir give byte-identical cohorts
    std::istringstream xml(params.toXml());
    for (std::string line; std::getline(xml, line);)
      if (line.find("<output_dir>") == std::string::npos) w.parametersXml += line + "\n";
    // e.g. rerunning DIR/generate-params.xml into DIR with --force; outputs that are devices
    std::vector<FileRole> outputs;
    for (const auto& f : generate::plannedOutputs(cohort, w))
      outputs.push_back({(std::filesystem::path(w.outputDir) / f).string(), "output"});
    ensureOutputsSafe(outputs, params.inputFiles());
    generate::writeCohort(cohort, w);
    return 0;
  });
}
