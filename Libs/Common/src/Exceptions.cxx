#include "pssm/Common/Exceptions.h"

namespace pssm {

std::string ParseIssue::format() const {
  if (file.empty()) return message;  // e.g. a command-line override: there is no file to name
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": " + message;
  return s;
}

static std::string joinIssues(const std::vector<ParseIssue>& issues) {
  std::string s;
  for (size_t i = 0; i < issues.size(); ++i) {
    if (i) s += "\n";
    s += issues[i].format();
  }
  return s;
}

ParseError::ParseError(std::vector<ParseIssue> issues)
    : Error(joinIssues(issues)), issues_(std::move(issues)) {
  if (issues_.empty()) issues_.push_back({"", 0, "", "unknown parse error"});
}

ParseError::ParseError(std::string file, int line, std::string key, std::string message)
    : ParseError(std::vector<ParseIssue>{{std::move(file), line, std::move(key), std::move(message)}}) {}

int exitCodeFor(const std::exception& e) {
  if (dynamic_cast<const InvalidArgument*>(&e) || dynamic_cast<const ParseError*>(&e) ||
      dynamic_cast<const IOError*>(&e))
    return 2;
  return 1;
}

}  // namespace pssm
