#pragma once
// The "analyze" parameter table (pssm-analyze) and its translation into AnalysisSettings.
// The reference system's analysis files (only <point_files>, optionally <domains_per_shape> and
// <group_ids>) are valid input unchanged.
#include "pssm/Analyze/Analysis.h"
#include "pssm/IO/CovariateFile.h"  // readCovariateCsv, the covariates file
#include "pssm/IO/Parameters.h"

namespace pssm {

const ParameterTable& analyzeParameterTable();

/// Settings from parsed parameters: reads the covariates CSV, checks group ids and file counts
/// against point_files. Throws ParseError naming the file and line (of the XML or the CSV).
AnalysisSettings analysisSettings(const Parameters& params);

}  // namespace pssm
