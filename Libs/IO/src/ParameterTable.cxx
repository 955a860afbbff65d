#include "pssm/IO/ParameterTable.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pssm/IO/Parameters.h"

namespace pssm {

const char* paramTypeName(ParamType t) {
  switch (t) {
    case ParamType::Int: return "integer";
    case ParamType::Double: return "number";
    case ParamType::Bool: return "0/1 flag";
    case ParamType::String: return "string";
    case ParamType::Path: return "path";
    case ParamType::IntList: return "list of integers";
    case ParamType::DoubleList: return "list of numbers";
    case ParamType::BoolList: return "list of 0/1 flags";
    case ParamType::StringList: return "list of strings";
    case ParamType::PathList: return "list of paths";
  }
  return "?";
}

bool isListType(ParamType t) {
  return t == ParamType::IntList || t == ParamType::DoubleList || t == ParamType::BoolList ||
         t == ParamType::StringList || t == ParamType::PathList;
}

ParameterTable::ParameterTable(std::string stage, std::string description)
    : stage_(std::move(stage)), description_(std::move(description)) {}

ParamSpec& ParameterTable::add(const std::string& key, ParamType type, const std::string& defaultText,
                               const std::string& doc) {
  if (find(key)) throw InvalidArgument("parameter table '" + stage_ + "' defines '" + key + "' twice");
  ParamSpec s;
  s.key = key;
  s.type = type;
  s.defaultText = defaultText;
  s.hasDefault = true;
  s.doc = doc;
  specs_.push_back(s);
  return specs_.back();
}

ParamSpec& ParameterTable::addNoDefault(const std::string& key, ParamType type, const std::string& doc) {
  ParamSpec& s = add(key, type, "", doc);
  s.hasDefault = false;
  return s;
}

ParamSpec& ParameterTable::addIgnored(const std::string& key, ParamType type, const std::string& doc) {
  ParamSpec& s = addNoDefault(key, type, doc);
  s.actedOn = false;
  return s;
}

void ParameterTable::addCheck(Check check) { checks_.push_back(std::move(check)); }

const ParamSpec* ParameterTable::find(const std::string& key) const {
  for (const auto& s : specs_)
    if (s.key == key) return &s;
  return nullptr;
}

static size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string ParameterTable::nearestKey(const std::string& key) const {
  std::string best;
  size_t bestD = std::string::npos;
  for (const auto& s : specs_) {
    size_t d = editDistance(key, s.key);
    if (d < bestD) {
      bestD = d;
      best = s.key;
    }
  }
  // close enough: at most a third of the length wrong (at least 2 edits allowed), and never
  // a rewrite of the whole word
  size_t limit = std::max<size_t>(2, key.size() / 3);
  return bestD <= limit && bestD < key.size() ? best : "";
}

static std::string rangeText(const ParamSpec& s) {
  bool lo = std::isfinite(s.minValue), hi = std::isfinite(s.maxValue);
  if (!lo && !hi) return "";
  if (lo && hi) return "[" + formatDouble(s.minValue) + ", " + formatDouble(s.maxValue) + "]";
  if (lo) return "≥ " + formatDouble(s.minValue);
  return "≤ " + formatDouble(s.maxValue);
}

std::string ParameterTable::markdown() const {
  std::ostringstream o;
  o << "# Parameters: " << stage_ << "\n\n"
    << "<!-- Generated from the parameter table in the source; do not edit by hand. -->\n\n"
    << description_ << "\n\n"
    << "| tag | type | default | range | required | description |\n"
    << "|---|---|---|---|---|---|\n";
  for (const auto& s : specs_) {
    std::string def = s.hasDefault ? (s.defaultText.empty() ? "(empty)" : "`" + s.defaultText + "`") : "—";
    std::string doc = s.doc;
    if (!s.actedOn) doc = "*Accepted for compatibility with the reference system; not acted on (warns).* " + doc;
    if (s.mustExist) doc += " Must name existing file(s).";
    o << "| `" << s.key << "` | " << paramTypeName(s.type) << " | " << def << " | " << rangeText(s) << " | "
      << (s.required ? "yes" : "") << " | " << doc << " |\n";
  }
  return o.str();
}

}  // namespace pssm
