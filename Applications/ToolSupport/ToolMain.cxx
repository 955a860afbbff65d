#include "ToolMain.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Progress.h"
#include "pssm/Common/Threads.h"
#include "pssm/Common/Version.h"

namespace pssm::tool {

void defaultPassiveWaitPolicy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (argv == nullptr || ::setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  std::fflush(nullptr);
  ::execv("/proc/self/exe", argv);
  // exec failed (no /proc): keep going with the runtime's default policy; children inherit PASSIVE
}

Tool::Tool(std::string name, std::string summary) : name_(std::move(name)), app_(std::move(summary), name_) {
  app_.set_version_flag("--version", std::string(name_) + " (ParticleSSM) " + PSSM_VERSION_STRING);
  app_.add_option("--threads", threads_,
                  "Number of threads (default: all cores; at most " + std::to_string(kMaxThreadCount) + ")")
      ->check(CLI::Range(0, kMaxThreadCount));
  app_.add_option("-v,--verbosity", verbosity_, "0 errors only, 1 progress (default), 2 details, 3 debug")
      ->check(CLI::Range(0, 3));
  app_.add_flag("-q,--quiet", quiet_, "Same as --verbosity 0");
  app_.add_option("--dump-params", dumpPath_, "Write the resolved parameters as XML to FILE and stop");
  app_.add_option("--param-docs", paramDocsDir_, "Write the Markdown reference of this tool's parameters into DIR and stop")
      ->group("");
  app_.add_flag("--validate", validate_,
                "Check parameters and that every input file exists; print the resolved parameters; do no work");
}

void Tool::addParameterFile(bool required) {
  auto* o = app_.add_option("params", paramFile_, "XML parameter file");
  if (required) o->required();
}

int Tool::main(int argc, char** argv, const std::function<int()>& body) {
  defaultPassiveWaitPolicy(argv);
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::cout << app_.help();
    return 0;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    // --param-docs needs none of the tool's required arguments
    if (paramDocsDir_.empty()) {
      std::cerr << name_ << ": error: " << e.what() << "\nRun '" << name_ << " --help' for usage.\n";
      return 2;
    }
  }
  if (!paramDocsDir_.empty()) {
    try {
      for (const auto* t : tables_) {
        const std::string md = t->markdown();
        writeFileAtomically(paramDocsDir_ + "/" + t->stage() + ".md", [&](std::ostream& o) { o << md; });
      }
    } catch (const std::exception& e) {
      std::cerr << name_ << ": error: " << e.what() << "\n";
      return exitCodeFor(e);
    }
    return 0;
  }
  if (quiet_) verbosity_ = 0;
  Logger::instance().setVerbosity(verbosity_ == 1 ? 1 : verbosity_);
  Progress::setVerbosity(verbosity_);
  setThreadCount(threads_);
  installTemporaryCleanup();  // SIGINT/SIGTERM/SIGHUP remove half-written temporaries
  try {
    return body();
  } catch (const std::exception& e) {
    int code = exitCodeFor(e);
    std::string msg = e.what();
    // one "tool: error:" prefix per line of a multi-problem report
    std::string out;
    size_t start = 0;
    while (start <= msg.size()) {
      size_t nl = msg.find('\n', start);
      std::string line = msg.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
      out += name_ + ": error: " + line + "\n";
      if (nl == std::string::npos) break;
      start = nl + 1;
    }
    std::cerr << out;
    return code;
  }
}

bool Tool::handleStandardModes(const Parameters& params) {
  if (!dumpPath_.empty()) {
    std::vector<FileRole> inputs = params.inputFiles();
    if (!paramFile_.empty()) inputs.push_back({paramFile_, "parameter file"});
    ensureOutputsSafe({{dumpPath_, "--dump-params"}}, inputs);
    const std::string xml = params.toXml();
    writeFileAtomically(dumpPath_, [&](std::ostream& o) { o << xml; });
    log::info("resolved parameters written to " + dumpPath_);
    return true;
  }
  if (validate_) {
    std::cout << params.toXml();
    std::cerr << name_ << ": " << (params.file().empty() ? std::string("parameters") : params.file()) << " is valid\n";
    return true;
  }
  return false;
}

std::optional<Parameters> Tool::load(const ParameterTable& table) {
  Parameters params = paramFile_.empty() ? Parameters(table) : parseParameterFile(paramFile_, table);
  if (paramFile_.empty()) {
    std::vector<ParseIssue> issues;
    params.validate(issues, {});
    if (!issues.empty()) throw ParseError(issues);
  }
  if (handleStandardModes(params)) return std::nullopt;
  return params;
}

}  // namespace pssm::tool
