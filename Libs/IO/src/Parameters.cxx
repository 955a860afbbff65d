#include "pssm/IO/Parameters.h"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "pssm/Common/Logger.h"

namespace fs = std::filesystem;

namespace pssm {

// ---- strict number parsing -----------------------------------------------------------------

bool parseIntStrict(const std::string& s, long long& out) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

bool parseDoubleStrict(const std::string& s, double& out) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  auto r = std::from_chars(b, e, out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

std::string formatDouble(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string formatDouble17(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

static std::vector<std::string> splitWs(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

static std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

static bool parseBoolToken(const std::string& t, bool& out) {
  if (t == "0" || t == "false" || t == "False" || t == "FALSE") return out = false, true;
  if (t == "1" || t == "true" || t == "True" || t == "TRUE") return out = true, true;
  return false;
}

// Check one value's text against its spec; returns "" or a message.
static std::string checkValue(const ParamSpec& spec, const std::string& text) {
  const std::string t = trim(text);
  auto tokens = splitWs(t);
  const bool list = isListType(spec.type);
  if (!list && spec.type != ParamType::String && spec.type != ParamType::Path) {
    if (tokens.empty()) return "tag <" + spec.key + "> expects a " + std::string(paramTypeName(spec.type)) + ", got nothing";
    if (tokens.size() > 1)
      return "tag <" + spec.key + "> expects one " + std::string(paramTypeName(spec.type)) + ", got '" + t + "'";
  }
  auto inRange = [&](double v) -> std::string {
    if (v < spec.minValue || v > spec.maxValue) {
      std::string r = std::isfinite(spec.minValue) && std::isfinite(spec.maxValue)
                          ? "[" + formatDouble(spec.minValue) + ", " + formatDouble(spec.maxValue) + "]"
                      : std::isfinite(spec.minValue) ? ">= " + formatDouble(spec.minValue)
                                                     : "<= " + formatDouble(spec.maxValue);
      return "tag <" + spec.key + "> value " + formatDouble(v) + " is out of range (must be " + r + ")";
    }
    return "";
  };
  for (const auto& tok : tokens) {
    switch (spec.type) {
      case ParamType::Int:
      case ParamType::IntList: {
        long long v;
        if (!parseIntStrict(tok, v))
          return "tag <" + spec.key + "> expects " + (list ? "integers" : "an integer") + ", got '" + tok + "'";
        if (v < -2147483647LL || v > 2147483647LL) return "tag <" + spec.key + "> value '" + tok + "' is too large";
        auto m = inRange(double(v));
        if (!m.empty()) return m;
        break;
      }
      case ParamType::Double:
      case ParamType::DoubleList: {
        double v;
        if (!parseDoubleStrict(tok, v))
          return "tag <" + spec.key + "> expects " + (list ? "numbers" : "a number") + ", got '" + tok + "'";
        auto m = inRange(v);
        if (!m.empty()) return m;
        break;
      }
      case ParamType::Bool:
      case ParamType::BoolList: {
        bool b;
        if (!parseBoolToken(tok, b))
          return "tag <" + spec.key + "> expects " + (list ? "0/1 flags" : "a 0/1 flag") + ", got '" + tok + "'";
        break;
      }
      default: break;
    }
  }
  return "";
}

// ---- Parameters ----------------------------------------------------------------------------

Parameters::Parameters(const ParameterTable& table, std::string baseDir) : table_(&table), baseDir_(std::move(baseDir)) {
  for (const auto& s : table.specs())
    if (s.hasDefault) values_[s.key] = Value{s.defaultText, 0, false};
}

const Parameters::Value* Parameters::value(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? nullptr : &it->second;
}

bool Parameters::has(const std::string& key) const { return value(key) != nullptr; }
bool Parameters::given(const std::string& key) const {
  auto v = value(key);
  return v && v->given;
}
int Parameters::line(const std::string& key) const {
  auto v = value(key);
  return v ? v->line : 0;
}

std::string Parameters::text(const std::string& key) const {
  if (!table_->find(key)) throw InvalidArgument("unknown parameter '" + key + "' in stage '" + table_->stage() + "'");
  auto v = value(key);
  if (!v) throw InvalidArgument("parameter '" + key + "' has no value and no default");
  return v->text;
}

std::vector<std::string> Parameters::tokens(const std::string& key) const { return splitWs(text(key)); }

int Parameters::getInt(const std::string& key) const {
  long long v = 0;
  auto t = tokens(key);
  if (t.size() != 1 || !parseIntStrict(t[0], v)) throw InvalidArgument("parameter '" + key + "' is not an integer");
  return static_cast<int>(v);
}

double Parameters::getDouble(const std::string& key) const {
  double v = 0;
  auto t = tokens(key);
  if (t.size() != 1 || !parseDoubleStrict(t[0], v)) throw InvalidArgument("parameter '" + key + "' is not a number");
  return v;
}

bool Parameters::getBool(const std::string& key) const {
  bool b = false;
  auto t = tokens(key);
  if (t.size() != 1 || !parseBoolToken(t[0], b)) throw InvalidArgument("parameter '" + key + "' is not a 0/1 flag");
  return b;
}

std::string Parameters::getString(const std::string& key) const { return trim(text(key)); }

static std::string resolvePath(const std::string& base, const std::string& p) {
  if (p.empty()) return p;
  fs::path path(p);
  if (path.is_absolute() || base.empty()) return path.lexically_normal().string();
  return (fs::path(base) / path).lexically_normal().string();
}

std::string Parameters::getPath(const std::string& key) const { return resolvePath(baseDir_, getString(key)); }

std::vector<int> Parameters::getIntList(const std::string& key) const {
  std::vector<int> out;
  for (const auto& t : tokens(key)) {
    long long v;
    if (!parseIntStrict(t, v)) throw InvalidArgument("parameter '" + key + "' is not a list of integers");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<double> Parameters::getDoubleList(const std::string& key) const {
  std::vector<double> out;
  for (const auto& t : tokens(key)) {
    double v;
    if (!parseDoubleStrict(t, v)) throw InvalidArgument("parameter '" + key + "' is not a list of numbers");
    out.push_back(v);
  }
  return out;
}

std::vector<bool> Parameters::getBoolList(const std::string& key) const {
  std::vector<bool> out;
  for (const auto& t : tokens(key)) {
    bool b;
    if (!parseBoolToken(t, b)) throw InvalidArgument("parameter '" + key + "' is not a list of 0/1 flags");
    out.push_back(b);
  }
  return out;
}

std::vector<std::string> Parameters::getStringList(const std::string& key) const { return tokens(key); }

std::vector<std::string> Parameters::getPathList(const std::string& key) const {
  std::vector<std::string> out;
  for (const auto& t : tokens(key)) out.push_back(resolvePath(baseDir_, t));
  return out;
}

void Parameters::set(const std::string& key, const std::string& text) {
  const ParamSpec* spec = table_->find(key);
  if (!spec) {
    std::string near = table_->nearestKey(key);
    throw ParseError("", 0, key, "unknown parameter '" + key + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  std::string m = checkValue(*spec, text);
  if (!m.empty()) throw ParseError("", 0, key, m);
  values_[key] = Value{trim(text), 0, true};
}

ParseIssue Parameters::issue(const std::string& key, const std::string& message) const {
  return ParseIssue{file_, line(key), key, message};
}

static std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

std::string Parameters::toXml() const {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" ?>\n<!-- ParticleSSM resolved parameters, stage '" << table_->stage() << "' -->\n";
  for (const auto& s : table_->specs()) {
    auto v = value(s.key);
    if (!v) continue;
    std::string t = trim(v->text);
    if (s.type == ParamType::Path) {
      t = getPath(s.key);
    } else if (s.type == ParamType::PathList) {
      std::string joined;
      for (const auto& p : getPathList(s.key)) joined += "\n" + p;
      t = joined.empty() ? "" : joined + "\n";
    } else if (s.type == ParamType::Double || s.type == ParamType::DoubleList) {
      std::string joined;
      for (double d : getDoubleList(s.key)) joined += (joined.empty() ? "" : " ") + formatDouble(d);
      t = joined;
    }
    o << "<" << s.key << ">" << xmlEscape(t) << "</" << s.key << ">\n";
  }
  return o.str();
}

void Parameters::validate(std::vector<ParseIssue>& issues, const ParseOptions& options, bool crossChecks) const {
  for (const auto& s : table_->specs()) {
    if (s.required && !given(s.key)) issues.push_back({file_, 0, s.key, "missing required tag <" + s.key + ">"});
    if (options.checkInputFiles && s.mustExist && has(s.key)) {
      std::vector<std::string> files;
      if (s.type == ParamType::PathList) files = getPathList(s.key);
      else if (!getString(s.key).empty()) files.push_back(getPath(s.key));
      for (const auto& f : files) {
        std::error_code ec;
        if (!fs::is_regular_file(f, ec))
          issues.push_back(issue(s.key, "tag <" + s.key + ">: input file '" + f + "' does not exist"));
        else if (!std::ifstream(f).good())
          issues.push_back(issue(s.key, "tag <" + s.key + ">: input file '" + f + "' is not readable"));
      }
    }
  }
  if (crossChecks)
    for (const auto& check : table_->checks()) check(*this, issues);
}

// ---- XML reading -----------------------------------------------------------------------------

Parameters parseParameterText(const std::string& text, const std::string& fileName, const ParameterTable& table,
                              const ParseOptions& options) {
  std::string base = fs::path(fileName).parent_path().string();
  Parameters params(table, base);
  params.file_ = fileName;
  std::vector<ParseIssue> issues;

  tinyxml2::XMLDocument doc;
  // The reference layout has several top-level elements; tinyxml2 accepts that as-is.
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw ParseError(fileName, doc.ErrorLineNum(), "", "malformed XML: " + std::string(doc.ErrorName()));
  }

  // Collect the elements holding tags: top level, or the children of a single root element.
  std::vector<const tinyxml2::XMLElement*> elems;
  for (auto* e = doc.FirstChildElement(); e; e = e->NextSiblingElement()) elems.push_back(e);
  if (elems.size() == 1 && !table.find(elems[0]->Name()) && elems[0]->FirstChildElement()) {
    const auto* root = elems[0];
    elems.clear();
    for (auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) elems.push_back(e);
  }

  std::set<std::string> seen;
  std::vector<std::string> ignoredGiven;
  for (const auto* e : elems) {
    const std::string key = e->Name();
    const int line = e->GetLineNum();
    const ParamSpec* spec = table.find(key);
    if (!spec) {
      std::string near = table.nearestKey(key);
      issues.push_back({fileName, line, key,
                        "unknown tag <" + key + ">" + (near.empty() ? "" : " (did you mean <" + near + ">?)")});
      continue;
    }
    if (seen.count(key)) {
      issues.push_back({fileName, line, key, "duplicated tag <" + key + "> (first given on line " +
                                                 std::to_string(params.line(key)) + ")"});
      continue;
    }
    seen.insert(key);
    if (e->FirstChildElement()) {
      issues.push_back({fileName, line, key, "tag <" + key + "> must hold text, not nested elements"});
      continue;
    }
    std::string value = e->GetText() ? e->GetText() : "";
    std::string m = checkValue(*spec, value);
    params.values_[key] = Parameters::Value{trim(value), line, true};
    if (!m.empty()) {
      issues.push_back({fileName, line, key, m});
      params.values_.erase(key);
      continue;
    }
    if (!spec->actedOn) ignoredGiven.push_back(key);
  }

  params.validate(issues, options, /*crossChecks=*/issues.empty());
  if (!issues.empty()) throw ParseError(issues);
  for (const auto& k : ignoredGiven)
    log::warning(fileName + ":" + std::to_string(params.line(k)) + ": tag <" + k +
                 "> is accepted for compatibility but ParticleSSM does not act on it yet");
  return params;
}

Parameters parseParameterFile(const std::string& path, const ParameterTable& table, const ParseOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IOError(path + ": parameter file does not exist");
  if (fs::is_directory(path, ec)) throw IOError(path + ": is a directory, not a parameter file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot read parameter file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseParameterText(ss.str(), path, table, options);
}

}  // namespace pssm
