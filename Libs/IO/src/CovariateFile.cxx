#include "pssm/IO/CovariateFile.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/FileNames.h"
#include "pssm/IO/Parameters.h"

namespace pssm {

std::vector<std::string> splitCsvFields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream ss(line);
  while (std::getline(ss, field, ',')) {
    const auto b = field.find_first_not_of(" \t\r");
    const auto e = field.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

namespace {

bool namesFile(const std::string& name, const std::string& listed) {
  const std::filesystem::path p(listed);
  return name == listed || name == p.filename().string() || name == p.stem().string() || name == subjectStem(listed);
}

}  // namespace

CovariateTable readCovariateCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError("cannot read covariates file " + path);
  CovariateTable t;
  t.path = path;
  int shapeCol = -1, subjectCol = -1, groupCol = -1;
  std::vector<int> numericCols;
  std::vector<std::vector<double>> rows;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto fields = splitCsvFields(line);
    if (t.columns.empty()) {
      t.columns = fields;
      t.headerLine = lineNo;
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string& h = fields[c];
        if (h.empty()) throw ParseError(path, lineNo, "", "empty column name in the header");
        for (std::size_t d = 0; d < c; ++d)
          if (fields[d] == h) throw ParseError(path, lineNo, h, "column '" + h + "' appears twice in the header");
        if (h == "shape")
          shapeCol = int(c);
        else if (h == "subject")
          subjectCol = int(c);
        else if (h == "group")
          groupCol = int(c);
        else {
          numericCols.push_back(int(c));
          t.names.push_back(h);
        }
      }
      continue;
    }
    if (fields.size() != t.columns.size())
      throw ParseError(path, lineNo, "", std::to_string(fields.size()) + " fields, the header has " +
                                             std::to_string(t.columns.size()));
    auto label = [&](int col, std::vector<std::string>& into) {
      if (col < 0) return;
      const std::string& v = fields[std::size_t(col)];
      const std::string& name = t.columns[std::size_t(col)];
      if (v.empty()) throw ParseError(path, lineNo, name, "empty " + name + " label");
      into.push_back(v);
    };
    label(shapeCol, t.shapes);
    label(subjectCol, t.subjects);
    label(groupCol, t.groups);
    std::vector<double> values;
    for (int c : numericCols) {
      const std::string& f = fields[std::size_t(c)];
      const std::string& h = t.columns[std::size_t(c)];
      double v = 0;
      if (!parseDoubleStrict(f, v) || !std::isfinite(v))
        throw ParseError(path, lineNo, h, "'" + f + "' is not a finite number (column " + h + ")");
      values.push_back(v);
    }
    rows.push_back(std::move(values));
    t.lines.push_back(lineNo);
  }
  if (t.columns.empty()) throw ParseError(path, 0, "", "empty covariates file (no header row)");
  t.values.resize(Eigen::Index(rows.size()), Eigen::Index(numericCols.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < numericCols.size(); ++c) t.values(Eigen::Index(r), Eigen::Index(c)) = rows[r][c];
  return t;
}

void checkCovariateRows(const CovariateTable& t, const std::vector<std::string>& shapeFiles) {
  std::vector<ParseIssue> issues;
  const std::size_t n = shapeFiles.size();
  if (std::size_t(t.rows()) != n) {
    const int at = t.lines.empty() ? t.headerLine : t.lines.back();
    throw ParseError(t.path, at, "", std::to_string(t.rows()) + " data rows for " + std::to_string(n) +
                                         " shapes (one row per shape, in the order of the shapes' files)");
  }
  std::map<std::string, int> shapeLine;
  for (std::size_t i = 0; i < t.shapes.size(); ++i) {
    const std::string& name = t.shapes[i];
    const int line = t.lines[i];
    const auto [it, fresh] = shapeLine.emplace(name, line);
    if (!fresh)
      issues.push_back({t.path, line, "shape",
                        "shape '" + name + "' is listed twice (also on line " + std::to_string(it->second) + ")"});
    else if (!namesFile(name, shapeFiles[i]))
      issues.push_back({t.path, line, "shape",
                        "row " + std::to_string(i + 1) + " names shape '" + name + "' but shape " +
                            std::to_string(i + 1) + " is " + shapeFiles[i]});
  }
  if (!t.subjects.empty() && !t.groups.empty()) {
    std::map<std::string, std::size_t> first;  // subject -> its first row
    for (std::size_t i = 0; i < t.subjects.size(); ++i) {
      const auto [it, fresh] = first.emplace(t.subjects[i], i);
      if (!fresh && t.groups[it->second] != t.groups[i])
        issues.push_back({t.path, t.lines[i], "group",
                          "subject '" + t.subjects[i] + "' is in group '" + t.groups[i] + "' here but in group '" +
                              t.groups[it->second] + "' on line " + std::to_string(t.lines[it->second]) +
                              " (contradicting rows)"});
    }
  }
  if (!issues.empty()) throw ParseError(issues);
}

ExplanatoryColumn explanatoryColumn(const CovariateTable& t, const std::string& column) {
  std::size_t c = 0;
  while (c < t.names.size() && t.names[c] != column) ++c;
  if (c == t.names.size()) {
    std::string known;
    for (const auto& n : t.names) known += (known.empty() ? "" : ", ") + n;
    throw ParseError(t.path, t.headerLine, column,
                     "no numeric column '" + column + "' (numeric columns: " + (known.empty() ? "none" : known) + ")");
  }
  ExplanatoryColumn e;
  const Vector v = t.values.col(Eigen::Index(c));
  e.values.assign(v.data(), v.data() + v.size());
  if (v.size() > 0 && !(v.maxCoeff() - v.minCoeff() > 1e-12 * v.cwiseAbs().maxCoeff()))
    throw ParseError(t.path, t.headerLine, column,
                     "column '" + column + "' is constant (all " + std::to_string(v.size()) + " values are " +
                         formatDouble(v(0)) + "): a time model needs an explanatory variable that varies");
  e.subjects = t.subjects;
  std::map<std::string, int> count;
  for (const auto& s : t.subjects) e.repeatedSubjects = e.repeatedSubjects || ++count[s] > 1;
  return e;
}

}  // namespace pssm
