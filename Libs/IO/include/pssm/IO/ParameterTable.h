#pragma once
// Parameter tables: one per stage. Each entry (key, type, default, range, doc, required) is the
// single source from which the XML reader validates, --dump-params writes and
// docs/parameters/<stage>.md is generated. No second copy of a default anywhere.
#include <deque>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "pssm/Common/Exceptions.h"

namespace pssm {

enum class ParamType { Int, Double, Bool, String, Path, IntList, DoubleList, BoolList, StringList, PathList };

/// Human name of a type ("integer", "list of numbers", ...), used in messages and docs.
const char* paramTypeName(ParamType t);
bool isListType(ParamType t);

struct ParamSpec {
  std::string key;
  ParamType type = ParamType::String;
  /// Default as text in XML syntax (lists whitespace-separated). Empty + !hasDefault = no default.
  std::string defaultText;
  bool hasDefault = false;
  bool required = false;
  double minValue = -std::numeric_limits<double>::infinity();  ///< applies to each number
  double maxValue = std::numeric_limits<double>::infinity();
  std::string doc;
  bool mustExist = false;  ///< Path/PathList naming input files: checked by validation
  bool actedOn = true;     ///< false: a reference-system tag accepted with a warning, not used

  // chaining setters, e.g. table.add(...).range(0, 1e9).input()
  ParamSpec& range(double lo, double hi) { minValue = lo; maxValue = hi; return *this; }
  ParamSpec& atLeast(double lo) { minValue = lo; return *this; }
  ParamSpec& requiredTag() { required = true; return *this; }
  ParamSpec& input() { mustExist = true; return *this; }
  ParamSpec& notActedOn() { actedOn = false; return *this; }
};

class Parameters;

class ParameterTable {
public:
  using Check = std::function<void(const Parameters&, std::vector<ParseIssue>&)>;

  ParameterTable(std::string stage, std::string description);

  /// Add a tag with a default ("" with hasDefault=true is an empty string/list default).
  ParamSpec& add(const std::string& key, ParamType type, const std::string& defaultText, const std::string& doc);
  /// Add a tag without a default (optional unless requiredTag() is called).
  ParamSpec& addNoDefault(const std::string& key, ParamType type, const std::string& doc);
  /// A tag of the reference system that ParticleSSM accepts but does not act on (warns when given).
  ParamSpec& addIgnored(const std::string& key, ParamType type, const std::string& doc);
  /// A cross-field check run after every tag parsed cleanly (list lengths etc.).
  void addCheck(Check check);

  const ParamSpec* find(const std::string& key) const;
  const std::deque<ParamSpec>& specs() const { return specs_; }
  const std::vector<Check>& checks() const { return checks_; }
  const std::string& stage() const { return stage_; }
  const std::string& description() const { return description_; }

  /// The known key closest to `key` (edit distance), or "" when nothing is close.
  std::string nearestKey(const std::string& key) const;

  /// Markdown reference page (docs/parameters/<stage>.md).
  std::string markdown() const;

private:
  std::string stage_, description_;
  std::deque<ParamSpec> specs_;
  std::vector<Check> checks_;
};

}  // namespace pssm
