#pragma once
// Resolved parameters of one stage: values read from an XML file (or set programmatically)
// on top of the table's defaults, with the file and line each value came from.
//
// XML layouts accepted (reference system compatible):
//   * top-level tags with no root element, optional <?xml ... ?> header, comments anywhere;
//   * the same tags under one root element of any name.
// Lists are whitespace-separated. Numbers are parsed strictly and locale-independently.
// Relative paths are resolved against the directory of the parameter file and returned absolute.
#include <map>
#include <set>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pssm/Common/AtomicFile.h"

#include "pssm/IO/ParameterTable.h"

namespace pssm {

struct ParseOptions {
  bool checkInputFiles = true;  ///< report input files (ParamSpec::mustExist) that do not exist
};

class Parameters {
public:
  /// All defaults of `table`; relative paths resolve against `baseDir` ("" = current directory).
  explicit Parameters(const ParameterTable& table, std::string baseDir = "");

  const ParameterTable& table() const { return *table_; }
  const std::string& file() const { return file_; }
  const std::string& baseDir() const { return baseDir_; }
  /// Every file the parameters name as an input (tags marked input(), resolved), each with its
  /// role "tag <key>", then the parameter file itself ("parameter file") when there is one: what
  /// no output may overwrite (ensureOutputsSafe).
  std::vector<FileRole> inputFiles() const;

  bool has(const std::string& key) const;    ///< a value exists (given or default)
  bool given(const std::string& key) const;  ///< explicitly given in the file or by set()
  int line(const std::string& key) const;    ///< line in file() where the key was given, 0 otherwise

  int getInt(const std::string& key) const;
  double getDouble(const std::string& key) const;
  bool getBool(const std::string& key) const;
  std::string getString(const std::string& key) const;
  std::string getPath(const std::string& key) const;  ///< resolved against baseDir(), absolute
  std::vector<int> getIntList(const std::string& key) const;
  std::vector<double> getDoubleList(const std::string& key) const;
  std::vector<bool> getBoolList(const std::string& key) const;
  std::vector<std::string> getStringList(const std::string& key) const;
  std::vector<std::string> getPathList(const std::string& key) const;  ///< each resolved

  /// Raw text of the value (as given or the default).
  std::string text(const std::string& key) const;
  /// Set a value from text (command-line overrides); throws ParseError on a bad value.
  void set(const std::string& key, const std::string& text);

  /// A ParseIssue pointing at where `key` was given (or at the file when it was not).
  ParseIssue issue(const std::string& key, const std::string& message) const;

  /// Resolved parameters as XML: every key, paths absolute. Reading it back gives the same values.
  std::string toXml() const;

  /// Validation after parsing: input files exist, cross checks. Appends issues.
  void validate(std::vector<ParseIssue>& issues, const ParseOptions& options, bool crossChecks = true) const;

private:
  friend Parameters parseParameterText(const std::string&, const std::string&, const ParameterTable&,
                                       const ParseOptions&);
  struct Value {
    std::string text;
    int line = 0;
    bool given = false;
  };
  const Value* value(const std::string& key) const;
  std::vector<std::string> tokens(const std::string& key) const;

  const ParameterTable* table_;
  std::string file_, baseDir_;
  int lastLine_ = 0;  ///< last line of the parsed file (where a missing tag is reported)
  std::set<std::string> rejected_;  ///< tags given with an invalid value
  std::map<std::string, Value> values_;
};

/// The largest parameter file read (bytes); a larger one is refused before reading.
constexpr std::uint64_t kMaxParameterFileBytes = 16u << 20;
/// The most values one list tag may hold.
constexpr std::size_t kMaxListValues = 1000000;

/// The whole text of a parameter file (`what` names it in messages: "parameter file", "groom
/// file"). Throws IOError before reading anything when the path does not exist, is not a regular
/// file (a directory, FIFO, device such as /dev/zero) or is larger than kMaxParameterFileBytes.
std::string readParameterFileText(const std::string& path, const std::string& what = "parameter file");

/// Read and validate a parameter file. Throws ParseError listing every problem found
/// (file and line each); warnings (tags accepted but not acted on) go to the logger. The file is
/// read with readParameterFileText.
Parameters parseParameterFile(const std::string& path, const ParameterTable& table,
                              const ParseOptions& options = {});
/// Same, from text; `fileName` is used in messages and its directory as baseDir.
Parameters parseParameterText(const std::string& text, const std::string& fileName, const ParameterTable& table,
                              const ParseOptions& options = {});

/// Strict, locale-independent number parsing. Return false on any trailing garbage.
bool parseIntStrict(const std::string& s, long long& out);
bool parseDoubleStrict(const std::string& s, double& out);
/// Shortest text that reads back to the same double (plain digits for 1e-4 <= |v| < 1e15).
std::string formatDouble(double v);
/// 17 significant digits (tables meant for other tools).
std::string formatDouble17(double v);
/// Text as XML element content (&, <, > escaped).
std::string xmlEscape(const std::string& s);

}  // namespace pssm
