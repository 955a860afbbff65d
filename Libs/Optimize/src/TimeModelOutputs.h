#pragma once
// The run's time-model outputs (internal name of the public pssm/Optimize/TimeModelOutputs.h).
#include "pssm/Optimize/TimeModelOutputs.h"

namespace pssm::detail {
using pssm::TimeModelOutputInfo;
using pssm::writeTimeModelOutputs;
}  // namespace pssm::detail
