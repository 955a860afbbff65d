#pragma once
// The "analyze" parameter table (pssm-analyze) and its translation into AnalysisSettings.
// The reference system's analysis files (only <point_files>, optionally <domains_per_shape> and
// <group_ids>) are valid input unchanged.
#include "pssm/Analyze/Analysis.h"
#include "pssm/IO/Parameters.h"

namespace pssm {

const ParameterTable& analyzeParameterTable();

/// Settings from parsed parameters: reads the covariates CSV, checks group ids and file counts
/// against point_files. Throws ParseError naming the file and line (of the XML or the CSV).
AnalysisSettings analysisSettings(const Parameters& params);

/// The covariates CSV: a header row of column names, then one row per shape in point_files order.
/// A column `subject` (optional) must name the shapes (file stem of their first particle file, or
/// the path as listed); a column `group` (optional) gives the group labels; every other column is a
/// numeric covariate. Empty lines and lines starting with '#' are skipped.
struct CovariateTable {
  std::vector<std::string> subjects;  ///< empty when there is no subject column
  std::vector<std::string> groups;    ///< empty when there is no group column
  std::vector<std::string> names;
  Matrix values;  ///< rows x names.size()
};
CovariateTable readCovariateCsv(const std::string& path);

}  // namespace pssm
