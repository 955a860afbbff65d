#pragma once
// The common command-line frame of every ParticleSSM executable (not installed: applications
// only). Gives --help, --version, --threads, --verbosity/--quiet, --dump-params FILE and
// --validate, maps exceptions to exit codes (0 ok, 1 runtime failure, 2 usage/configuration)
// and prints errors as "<tool>: error: <message>" on stderr.
#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>

#include "pssm/IO/Parameters.h"

namespace pssm::tool {

/// A passive OpenMP wait policy unless the user chose one: when neither OMP_WAIT_POLICY nor
/// GOMP_SPINCOUNT is set, set OMP_WAIT_POLICY=PASSIVE and re-execute the program
/// (/proc/self/exe, the same argv) so that the OpenMP runtime, which reads its environment once
/// when it is loaded (before main), sleeps between parallel regions instead of spinning (libgomp's
/// default spins ~300000 rounds, which burns shared cores). Returns only when nothing had to be
/// done or the re-execution failed (the run then goes on with the runtime's default). Call it first
/// in main, before any parallel region and before any output. Tool::main calls it.
void defaultPassiveWaitPolicy(char** argv);

class Tool {
public:
  Tool(std::string name, std::string summary);

  /// Add tool-specific options and positionals here before main().
  CLI::App& app() { return app_; }
  /// Register the positional parameter file.
  void addParameterFile(bool required);
  const std::string& parameterFile() const { return paramFile_; }
  bool validateOnly() const { return validate_; }
  const std::string& dumpPath() const { return dumpPath_; }
  int verbosity() const { return verbosity_; }

  /// Parse argv, apply threads/verbosity, run body, map exceptions to exit codes.
  int main(int argc, char** argv, const std::function<int()>& body);

  /// Read the parameter file (or defaults when none) against `table`, then handle
  /// --dump-params / --validate. Returns std::nullopt when one of those handled the run
  /// (the body should then return 0).
  std::optional<Parameters> load(const ParameterTable& table);
  /// The same for parameters built by the caller (e.g. from flags).
  bool handleStandardModes(const Parameters& params);

  const std::string& name() const { return name_; }
  /// Register a parameter table for --param-docs DIR (writes DIR/<stage>.md and stops).
  void addTable(const ParameterTable& table) { tables_.push_back(&table); }

private:
  std::string name_;
  CLI::App app_;
  std::vector<const ParameterTable*> tables_;
  std::string paramFile_, dumpPath_, paramDocsDir_;
  bool validate_ = false, quiet_ = false;
  int verbosity_ = 1, threads_ = 0;
};

}  // namespace pssm::tool
