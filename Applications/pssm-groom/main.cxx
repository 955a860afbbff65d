// pssm-groom: segmentations -> distance transforms (+ meshes, transforms, a cohort report).
//   pssm-groom groom.xml                       native file: <groom> with <steps>
//   pssm-groom torus.groom.xml isolate ...     reference v1.4 file, tools on the command line
#include <iostream>

#include "ToolMain.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Groom/GroomConfig.h"
#include "pssm/Groom/StepCatalog.h"

int main(int argc, char** argv) {
  using namespace pssm;
  tool::Tool t("pssm-groom", "Groom segmentations into distance transforms, meshes and transforms");
  t.addParameterFile(false);  // optional only so that --param-docs runs without one
  std::vector<std::string> tools;
  bool keepGoing = false;
  std::string report;
  t.app().add_option("tools", tools, "v1.4 files only: tools to run in order (" + [] {
    std::string s;
    for (const auto& x : groom::v14Tools()) s += (s.empty() ? "" : " ") + x;
    return s;
  }() + ")");
  t.app().add_flag("--keep-going", keepGoing, "Groom the other subjects when one fails (the failure is reported)");
  t.app().add_option("--report", report, "Cohort report CSV (overrides the file's default)");
  t.addTable(groom::groomTable());
  t.addTable(groom::groomV14Table());
  for (const auto& s : groom::stepCatalog()) t.addTable(s.table());

  return t.main(argc, argv, [&]() -> int {
    const std::string& file = t.parameterFile();
    if (file.empty()) throw InvalidArgument("a groom file is required (run 'pssm-groom --help' for usage)");
    const bool native = groom::isNativeGroomFile(file);
    if (native && !tools.empty())
      throw InvalidArgument(file + ": tools on the command line are for v1.4 groom files; a native file lists its "
                                   "steps in <steps>");
    if (!t.dumpPath().empty()) {
      if (native) throw InvalidArgument("--dump-params works on v1.4 groom files; native files are complete as written");
      t.handleStandardModes(parseParameterFile(file, groom::groomV14Table()));
      return 0;
    }
    groom::GroomSetup setup = native ? groom::loadNativeGroom(file) : groom::loadV14Groom(file, tools);
    if (setup.verbose > 0 && t.verbosity() == 1) Logger::instance().setLevel(LogLevel::Info);
    setup.job.keepGoing = keepGoing;
    if (!report.empty()) setup.job.reportPath = report;
    if (t.validateOnly()) {
      setup.pipeline.checkInputs(setup.job);
      std::cout << "steps:";
      for (const auto& n : setup.pipeline.stepNames()) std::cout << " " << n;
      std::cout << "\nsubjects: " << setup.job.inputs.size() << "\n";
      for (std::size_t i = 0; i < setup.job.inputs.size(); ++i)
        std::cout << "  " << setup.job.inputs[i] << " -> " << setup.job.outputs.at(i) << "\n";
      std::cerr << "pssm-groom: " << file << " is valid\n";
      return 0;
    }
    const groom::GroomResult result = setup.pipeline.run(setup.job);
    const std::size_t failed = result.failed();
    std::cout << "groomed " << result.subjects.size() - failed << " of " << result.subjects.size() << " subjects";
    if (!setup.job.reportPath.empty()) std::cout << "; report " << setup.job.reportPath;
    std::cout << "\n";
    if (failed) {
      for (const auto& r : result.subjects)
        if (!r.ok) std::cerr << "pssm-groom: error: subject " << r.name << " (" << r.input << "): " << r.error << "\n";
      return 2;
    }
    return 0;
  });
}
