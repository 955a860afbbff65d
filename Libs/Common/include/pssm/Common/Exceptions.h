#pragma once
// The small exception hierarchy of ParticleSSM. The library throws these and never exits;
// applications map them to exit codes (see exitCodeFor): configuration problems -> 2,
// runtime failures -> 1.
#include <stdexcept>
#include <string>
#include <vector>

namespace pssm {

/// Base of all ParticleSSM errors.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A caller passed a value that violates a documented precondition (bad input data included).
class InvalidArgument : public Error {
public:
  using Error::Error;
};

/// One problem found while reading a parameter or data file.
struct ParseIssue {
  std::string file;  ///< path as given by the user
  int line = 0;      ///< 1-based; 0 when the problem concerns the whole file
  std::string key;   ///< offending tag or field, may be empty
  std::string message;
  /// "file:line: message" (line omitted when 0, file omitted when empty)
  std::string format() const;
};

/// One or more problems in a parameter/data file; all problems of a file are collected.
class ParseError : public Error {
public:
  explicit ParseError(std::vector<ParseIssue> issues);
  ParseError(std::string file, int line, std::string key, std::string message);
  const std::vector<ParseIssue>& issues() const { return issues_; }
  const std::string& file() const { return issues_.front().file; }
  int line() const { return issues_.front().line; }
  const std::string& key() const { return issues_.front().key; }

private:
  std::vector<ParseIssue> issues_;
};

/// File system or format failure (missing file, unreadable, cannot write).
class IOError : public Error {
public:
  using Error::Error;
};

/// A numerical procedure failed (singular matrix, non-finite value, no convergence).
class NumericalError : public Error {
public:
  using Error::Error;
};

/// Exit code convention: 0 ok, 1 runtime failure, 2 usage or configuration error.
/// InvalidArgument, ParseError and IOError on inputs are configuration errors (2);
/// NumericalError and anything else are runtime failures (1).
int exitCodeFor(const std::exception& e);

}  // namespace pssm
