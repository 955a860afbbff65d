#pragma once
// The "generate" parameter table (the single source of every default of pssm-generate) and the
// conversion of resolved parameters into GenerateOptions / WriteOptions.
#include "pssm/Generate/Cohort.h"
#include "pssm/Generate/CohortWriter.h"
#include "pssm/IO/Parameters.h"

namespace pssm::generate {

/// The table, with its cross checks (family names, list lengths per family, ranges that depend
/// on other tags). Built once.
const ParameterTable& generateParameterTable();

/// Options for drawCohort. Call on parameters that passed validation.
GenerateOptions generateOptions(const Parameters& params);
/// Options for writeCohort (outputDir from <output_dir>; force and parametersXml left default).
WriteOptions writeOptions(const Parameters& params);

}  // namespace pssm::generate
