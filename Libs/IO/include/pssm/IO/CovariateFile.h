#pragma once
// The covariates file (CSV) read by pssm-analyze and, for the time models, by pssm-optimize,
// pssm-initialize and pssm-permute (docs/conventions.md, "Covariates file"):
//   * a header row of column names, then one row per shape in the order of the shapes'
//     files (point_files / inputs);
//   * optional column `shape`: the shape's name, checked against its file (stem, file name, or
//     the path as listed);
//   * optional column `subject`: the individual the shape belongs to. Shapes of one individual
//     (several visits) repeat its id; a time model then is linear mixed effects, and with all
//     ids distinct (or no column) it is a regression;
//   * optional column `group`: the group label (an individual stays in one group);
//   * every other column is numeric (finite numbers only).
// Empty lines and lines starting with '#' are skipped. Every error is a ParseError naming the
// file and its line.
#include <string>
#include <vector>

#include "pssm/Common/Types.h"

namespace pssm {

/// The fields of one CSV line (split at commas, each trimmed of blanks; no quoting).
std::vector<std::string> splitCsvFields(const std::string& line);

struct CovariateTable {
  std::string path;                   ///< as given
  int headerLine = 0;                 ///< line of the header row
  std::vector<std::string> columns;   ///< every column name, in file order
  std::vector<std::string> shapes;    ///< the `shape` column (empty when there is none)
  std::vector<std::string> subjects;  ///< the `subject` column (empty when there is none)
  std::vector<std::string> groups;    ///< the `group` column (empty when there is none)
  std::vector<std::string> names;     ///< numeric columns, in file order
  Matrix values;                      ///< rows x names.size()
  std::vector<int> lines;             ///< file line of each data row
  int rows() const { return int(lines.size()); }
};

/// Reads and parses the file: header, field counts, finite numbers, non-empty shape, subject
/// and group entries. ParseError (file:line) on a bad row, IOError when it cannot be read.
CovariateTable readCovariateCsv(const std::string& path);

/// Checks the table against the shapes it describes, `shapeFiles` holding one file per shape
/// (its first domain's): one data row per shape; each `shape` entry names its shape; no shape
/// named twice; no subject in two groups (contradicting rows). ParseError listing every problem,
/// each with the file and line.
void checkCovariateRows(const CovariateTable& table, const std::vector<std::string>& shapeFiles);

/// The explanatory variable of a time model: numeric column `column`, with the subjects.
struct ExplanatoryColumn {
  std::vector<double> values;         ///< one per row
  std::vector<std::string> subjects;  ///< the `subject` column, or empty
  /// Some subject id occurs on more than one row (longitudinal data: mixed effects).
  bool repeatedSubjects = false;
};
/// ParseError at the header line when `column` is not a numeric column (the message lists
/// them) or its values are all equal.
ExplanatoryColumn explanatoryColumn(const CovariateTable& table, const std::string& column);

}  // namespace pssm
