// pssm-analyze: PCA, model evaluation, group tests, tables and the HTML report of a cohort's
// world particles (docs/algorithms/pca.md, evaluation.md, group-tests.md, report.md).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>
#include <vector>

#include "ToolMain.h"
#include "pssm/Analyze/Analysis.h"
#include "pssm/Analyze/AnalyzeParameters.h"
#include "pssm/Analyze/CorrespondenceError.h"
#include "pssm/Common/AtomicFile.h"
#include "pssm/Analyze/Report.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/MeshIO.h"

namespace {

namespace fs = std::filesystem;

std::string stemOf(const fs::path& p) {
  std::string name = p.filename().string();
  for (const char* ext : {".transform.txt", ".particles", ".txt"})
    if (name.size() > std::string(ext).size() && name.compare(name.size() - std::string(ext).size(), std::string::npos, ext) == 0)
      return name.substr(0, name.size() - std::string(ext).size());
  return p.stem().string();
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), std::string::npos, tail) == 0;
}

// The files of a directory whose names end in `tail`, sorted by name.
std::vector<std::string> listDir(const fs::path& dir, const std::string& tail) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && endsWith(e.path().filename().string(), tail)) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// --particles: files as given, or one directory: its *_local.particles, else its *.particles.
std::vector<std::string> particleArgs(const std::vector<std::string>& args) {
  if (args.size() == 1 && fs::is_directory(args.front())) {
    auto files = listDir(args.front(), "_local.particles");
    if (files.empty()) files = listDir(args.front(), ".particles");
    if (files.empty()) throw pssm::IOError("--particles: no .particles files in directory " + args.front());
    return files;
  }
  return args;
}

std::vector<std::string> particleArgsOrEmpty(const std::vector<std::string>& args) {
  return args.empty() ? args : particleArgs(args);
}

// --ground-truth / --ground-truth-transforms: files as given (same order as the particles), or one
// directory whose files are matched to the particle files by name: the file whose stem is the
// longest prefix of the particle file's stem followed by '_' or the end ("ell_03" for
// "ell_03_DT_local.particles").
std::vector<std::string> matchedArgs(const std::string& flag, const std::vector<std::string>& args,
                                     const std::vector<std::string>& particles, const std::string& tail) {
  if (!(args.size() == 1 && fs::is_directory(args.front()))) return args;
  const auto candidates = listDir(args.front(), tail);
  std::vector<std::string> out;
  for (const auto& p : particles) {
    const std::string ps = stemOf(p);
    std::string best;
    std::size_t bestLength = 0;
    for (const auto& c : candidates) {
      const std::string cs = stemOf(c);
      if (cs.size() > bestLength && ps.compare(0, cs.size(), cs) == 0 && (ps.size() == cs.size() || ps[cs.size()] == '_')) {
        best = c;
        bestLength = cs.size();
      }
    }
    if (best.empty())
      throw pssm::IOError(flag + ": no file in " + args.front() + " matches particle file " + p + " (a *" + tail +
                          " whose name without the extension starts the particle file's name)");
    out.push_back(best);
  }
  return out;
}

// --correspondence-error's outputs, checked against its inputs before any work.
void checkCorrespondenceOutputs(const std::string& dir, const std::vector<std::vector<std::string>>& inputLists) {
  std::vector<pssm::FileRole> inputs;
  for (const auto& list : inputLists)
    for (const auto& f : list) inputs.push_back({f, "input"});
  std::vector<pssm::FileRole> outputs;
  for (const char* name : {"correspondence_error.csv", "correspondence_coverage.csv", "correspondence_error.json"})
    outputs.push_back({(fs::path(dir) / name).string(), "output"});
  pssm::ensureOutputsSafe(outputs, inputs);
}

// --correspondence-error's outputs: the two tables, the JSON summary and two lines on stdout.
void writeCorrespondenceOnly(const pssm::CorrespondenceErrorResult& r, const std::string& dir) {
  pssm::writeCorrespondenceErrorTables(r, dir);
  const std::string json = pssm::correspondenceErrorJson(r) + "\n";
  pssm::writeFileAtomically((fs::path(dir) / "correspondence_error.json").string(), [&](std::ostream& o) { o << json; });
  std::cout << pssm::correspondenceErrorSummary(r);
}

}  // namespace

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
  bool correspondenceOnly = false;
  std::vector<std::string> ceParticles, ceGroundTruth, ceTransforms;
  tool.app().add_flag("--correspondence-error", correspondenceOnly,
                      "Only the correspondence error against ground truth (docs/algorithms/correspondence-error.md): "
                      "prints median/p90/max, writes correspondence_error.csv, correspondence_coverage.csv and "
                      "correspondence_error.json into the output directory (default: the current one)");
  tool.app().add_option("--particles", ceParticles,
                        "With --correspondence-error: particle files (one per shape) or one directory (its "
                        "*_local.particles, else *.particles, by name)");
  tool.app().add_option("--ground-truth", ceGroundTruth,
                        "With --correspondence-error: ground-truth files in particle order, or one directory (matched "
                        "by name: the .particles file whose name starts the particle file's name)");
  tool.app().add_option("--ground-truth-transforms", ceTransforms,
                        "With --correspondence-error: particles' frame -> ground truth's frame transforms "
                        "(pssm-groom's *.transform.txt), files in particle order or one directory (matched by name)");
  return tool.main(argc, argv, [&]() -> int {
    if (!correspondenceOnly && (!ceParticles.empty() || !ceGroundTruth.empty() || !ceTransforms.empty()))
      throw InvalidArgument("--particles, --ground-truth and --ground-truth-transforms need --correspondence-error");
    if (correspondenceOnly && tool.parameterFile().empty()) {
      if (ceParticles.empty() || ceGroundTruth.empty())
        throw InvalidArgument("--correspondence-error needs --particles and --ground-truth (or an analysis file "
                              "with <ground_truth_files>)");
      const auto particles = particleArgs(ceParticles);
      const auto truth = matchedArgs("--ground-truth", ceGroundTruth, particles, ".particles");
      const auto transforms =
          ceTransforms.empty() ? std::vector<std::string>() : matchedArgs("--ground-truth-transforms", ceTransforms,
                                                                          particles, ".transform.txt");
      const std::string dir = outputDir ? fs::absolute(*outputDir).string() : fs::current_path().string();
      checkCorrespondenceOutputs(dir, {particles, truth, transforms});
      writeCorrespondenceOnly(correspondenceErrorFromFiles(particles, truth, transforms), dir);
      return 0;
    }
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
    if (tool.dumpPath().empty()) {
      // the meshes are read late (reconstruction, report): their structure is checked now, and
      // in --validate (a bad PLY would otherwise abort inside VTK's reader)
      if (params.given("mesh_files"))
        for (const auto& m : params.getPathList("mesh_files")) checkMeshFile(m);
      if (params.given("template_mesh")) checkMeshFile(params.getPath("template_mesh"));
    }
    if (tool.handleStandardModes(params)) return 0;
    AnalysisSettings settings = analysisSettings(params);
    if (settings.outputDir.empty()) settings.outputDir = std::filesystem::current_path().string();
    if (correspondenceOnly) {
      std::vector<std::string> ins = settings.pointFiles;
      for (const auto* list : {&settings.groundTruthPointFiles, &settings.groundTruthFiles, &settings.groundTruthTransforms})
        ins.insert(ins.end(), list->begin(), list->end());
      checkCorrespondenceOutputs(settings.outputDir, {ins, particleArgsOrEmpty(ceParticles)});
    } else {
      // the analysis names its files itself (tables, mode and group particle files, the report's
      // pictures) inside output_dir: no input may lie there
      std::vector<FileRole> inputs;
      for (const auto& f : params.inputFiles())
        if (f.role != "parameter file") inputs.push_back(f);  // no output of the analysis has its name
      ensureOutputDirectorySafe({settings.outputDir, "output_dir"}, inputs);
    }
    if (correspondenceOnly) {
      if (!ceParticles.empty()) settings.groundTruthPointFiles = particleArgs(ceParticles);
      const auto& compared = settings.groundTruthPointFiles.empty() ? settings.pointFiles : settings.groundTruthPointFiles;
      if (!ceGroundTruth.empty()) settings.groundTruthFiles = matchedArgs("--ground-truth", ceGroundTruth, compared, ".particles");
      if (!ceTransforms.empty())
        settings.groundTruthTransforms = matchedArgs("--ground-truth-transforms", ceTransforms, compared, ".transform.txt");
      if (settings.groundTruthFiles.empty())
        throw InvalidArgument("--correspondence-error: the analysis file has no <ground_truth_files> and no "
                              "--ground-truth was given");
      writeCorrespondenceOnly(
          correspondenceErrorFromFiles(compared, settings.groundTruthFiles, settings.groundTruthTransforms),
          settings.outputDir);
      return 0;
    }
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
