#pragma once
// The catalog of grooming steps: name, parameter table, factory. The native groom XML, the v1.4
// compatibility driver and the generated docs all use it.
#include <memory>
#include <string>
#include <vector>

#include "pssm/Groom/Step.h"
#include "pssm/IO/Parameters.h"

namespace pssm::groom {

struct StepInfo {
  std::string name;
  std::string summary;
  const ParameterTable& (*table)();
  std::unique_ptr<Step> (*make)(const Parameters& p);
};

const std::vector<StepInfo>& stepCatalog();
/// nullptr when unknown.
const StepInfo* findStep(const std::string& name);
/// Step with every parameter at its default (throws ParseError if a required one is missing).
std::unique_ptr<Step> makeDefaultStep(const std::string& name);

}  // namespace pssm::groom
