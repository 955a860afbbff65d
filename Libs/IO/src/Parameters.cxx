#include "pssm/IO/Parameters.h"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include "pssm/Common/Logger.h"

namespace fs = std::filesystem;

namespace pssm {

// ---- strict number parsing -----------------------------------------------------------------

// from_chars is locale-independent and accepts no leading whitespace or trailing garbage.
// One optional leading '+' is allowed (from_chars itself only takes '-').
static bool skipPlus(const char*& b, const char* e) {
  if (b == e) return false;
  if (*b == '+') {
    ++b;
    if (b == e || *b == '-' || *b == '+') return false;
  }
  return true;
}

bool parseIntStrict(const std::string& s, long long& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (!skipPlus(b, e)) return false;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

bool parseDoubleStrict(const std::string& s, double& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (!skipPlus(b, e)) return false;
  auto r = std::from_chars(b, e, out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

std::string formatDouble(double v) {
  // Shortest text that reads back bitwise; plain digits for everyday magnitudes (2000000, not
  // 2e+06), exponent form for very small or large ones.
  char buf[400];
  const double a = std::fabs(v);
  const bool plain = a == 0 || (a >= 1e-4 && a < 1e15);
  auto r = std::to_chars(buf, buf + sizeof buf, v, plain ? std::chars_format::fixed : std::chars_format::general);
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
static std::size_t countWords(const std::string& s) {
  std::size_t n = 0;
  bool inWord = false;
  for (char c : s) {
    const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
    if (!space && !inWord) ++n;
    inWord = !space;
  }
  return n;
}

static std::string checkValue(const ParamSpec& spec, const std::string& text) {
  const std::string t = trim(text);
  const bool list = isListType(spec.type);
  if (list) {
    const std::size_t n = countWords(t);
    if (n > kMaxListValues)
      return "tag <" + spec.key + "> lists " + std::to_string(n) + " values, more than the limit of " +
             std::to_string(kMaxListValues);
  }
  auto tokens = splitWs(t);
  if (!list && spec.type != ParamType::String && spec.type != ParamType::Path) {
    if (tokens.empty()) {
      const std::string name = paramTypeName(spec.type);
      const bool vowel = std::string("aeiou").find(name[0]) != std::string::npos;
      return "tag <" + spec.key + "> expects " + (vowel ? "an " : "a ") + name + ", got nothing";
    }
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

// Relative paths resolve against the parameter file's directory and come back absolute, so
// resolved parameters (--dump-params) mean the same wherever they are read from.
static std::string resolvePath(const std::string& base, const std::string& p) {
  if (p.empty()) return p;
  fs::path path(p);
  if (!path.is_absolute()) path = fs::absolute(base.empty() ? path : fs::path(base) / path);
  path = path.lexically_normal();
  if (!path.has_filename() && path.has_relative_path()) path = path.parent_path();  // "dir/" -> "dir"
  return path.string();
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

std::string xmlEscape(const std::string& s) {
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

std::vector<FileRole> Parameters::inputFiles() const {
  std::vector<FileRole> out;
  for (const auto& s : table_->specs()) {
    if (!s.mustExist || !has(s.key)) continue;
    if (s.type == ParamType::PathList) {
      for (const auto& f : getPathList(s.key)) out.push_back({f, "tag <" + s.key + ">"});
    } else if (s.type == ParamType::Path && !getString(s.key).empty()) {
      out.push_back({getPath(s.key), "tag <" + s.key + ">"});
    }
  }
  if (!file_.empty()) out.push_back({file_, "parameter file"});
  return out;
}

void Parameters::validate(std::vector<ParseIssue>& issues, const ParseOptions& options, bool crossChecks) const {
  bool allRequired = true;
  for (const auto& s : table_->specs()) {
    // A missing tag has no line of its own: point at the end of the file, where it would go.
    if (s.required && !given(s.key) && !rejected_.count(s.key)) {
      issues.push_back({file_, lastLine_, s.key, "missing required tag <" + s.key + ">"});
      allRequired = false;
    }
    if (options.checkInputFiles && s.mustExist && has(s.key)) {
      std::vector<std::string> files;
      if (s.type == ParamType::PathList) files = getPathList(s.key);
      else if (!getString(s.key).empty()) files.push_back(getPath(s.key));
      for (const auto& f : files) {
        std::error_code ec;
        const fs::file_status st = fs::status(f, ec);
        if (!fs::exists(st))
          issues.push_back(issue(s.key, "tag <" + s.key + ">: input file '" + f + "' does not exist"));
        else if (!fs::is_regular_file(st))
          issues.push_back(issue(s.key, "tag <" + s.key + ">: input file '" + f + "' is not a regular file (" +
                                            (fs::is_directory(st) ? "a directory"
                                             : fs::is_fifo(st)    ? "a FIFO"
                                             : fs::is_character_file(st) || fs::is_block_file(st) ? "a device"
                                                                                                  : "a special file") +
                                            ")"));
        else if (!std::ifstream(f).good())
          issues.push_back(issue(s.key, "tag <" + s.key + ">: input file '" + f + "' is not readable"));
      }
    }
  }
  // Cross checks read values, so they run only when every required tag is there.
  if (crossChecks && allRequired) {
    for (const auto& check : table_->checks()) {
      try {
        check(*this, issues);
      } catch (const Error& e) {
        issues.push_back({file_, 0, "", e.what()});
      }
    }
  }
}

// ---- XML reading -----------------------------------------------------------------------------

static std::string describeXmlError(tinyxml2::XMLError err) {
  switch (err) {
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT: return "the file holds no XML elements";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT: return "closing tag does not match the open tag";
    case tinyxml2::XML_ERROR_PARSING_ELEMENT: return "cannot parse element (unclosed or misspelled tag?)";
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE: return "cannot parse attribute";
    case tinyxml2::XML_ERROR_PARSING_TEXT: return "cannot parse text (a stray '<' or '&'?)";
    case tinyxml2::XML_ERROR_PARSING_COMMENT: return "unterminated comment";
    case tinyxml2::XML_ERROR_PARSING_DECLARATION: return "malformed <?xml ... ?> declaration";
    case tinyxml2::XML_ERROR_PARSING_CDATA: return "malformed CDATA section";
    case tinyxml2::XML_ERROR_PARSING_UNKNOWN: return "malformed <! ... > construct";
    default: return tinyxml2::XMLDocument::ErrorIDToName(err);
  }
}

static bool isBlank(const char* t) { return !t || std::string(t).find_first_not_of(" \t\r\n") == std::string::npos; }

// Text content of a parameter element: every text node, comments skipped (so a comment inside a
// list does not cut the list short). Nested elements are reported.
static bool elementText(const tinyxml2::XMLElement* e, std::string& out) {
  for (auto* n = e->FirstChild(); n; n = n->NextSibling()) {
    if (n->ToElement()) return false;
    if (auto* t = n->ToText()) out += std::string(" ") + t->Value() + " ";
  }
  return true;
}

Parameters parseParameterText(const std::string& text, const std::string& fileName, const ParameterTable& table,
                              const ParseOptions& options) {
  std::string base = fs::path(fileName).parent_path().string();
  Parameters params(table, base);
  params.file_ = fileName;
  params.lastLine_ = static_cast<int>(std::count(text.begin(), text.end(), '\n')) +
                     (!text.empty() && text.back() != '\n' ? 1 : 0);
  std::vector<ParseIssue> issues;

  tinyxml2::XMLDocument doc;
  // The reference layout has several top-level elements; tinyxml2 accepts that as-is.
  tinyxml2::XMLError err = doc.Parse(text.c_str(), text.size());
  if (err != tinyxml2::XML_SUCCESS)
    throw ParseError(fileName, doc.ErrorLineNum(), "", "malformed XML: " + describeXmlError(err));

  // The elements holding tags: top level, or the children of a single root element.
  const tinyxml2::XMLNode* holder = &doc;
  int elementCount = 0;
  for (auto* e = doc.FirstChildElement(); e; e = e->NextSiblingElement()) ++elementCount;
  const auto* first = doc.FirstChildElement();
  if (elementCount == 1 && !table.find(first->Name()) && first->FirstChildElement()) {
    holder = first;
    if (first->FirstAttribute())
      issues.push_back({fileName, first->GetLineNum(), "",
                        std::string("root element <") + first->Name() + "> has attribute '" +
                            first->FirstAttribute()->Name() + "'; parameter files take no attributes"});
  }

  std::map<std::string, int> seen;  // key -> line first given
  std::vector<std::string> ignoredGiven;
  for (auto* n = holder->FirstChild(); n; n = n->NextSibling()) {
    if (auto* t = n->ToText()) {
      if (!isBlank(t->Value()))
        issues.push_back({fileName, t->GetLineNum(), "", "text outside any tag: '" + trim(t->Value()).substr(0, 40) + "'"});
      continue;
    }
    const tinyxml2::XMLElement* e = n->ToElement();
    if (!e) continue;  // comments, declaration
    const std::string key = e->Name();
    const int line = e->GetLineNum();
    const ParamSpec* spec = table.find(key);
    if (!spec) {
      std::string near = table.nearestKey(key);
      issues.push_back({fileName, line, key,
                        "unknown tag <" + key + ">" + (near.empty() ? "" : " (did you mean <" + near + ">?)")});
      continue;
    }
    auto [it, fresh] = seen.emplace(key, line);
    if (!fresh) {
      issues.push_back({fileName, line, key,
                        "duplicated tag <" + key + "> (first given on line " + std::to_string(it->second) + ")"});
      continue;
    }
    if (e->FirstAttribute()) {
      issues.push_back({fileName, line, key,
                        "tag <" + key + "> has attribute '" + e->FirstAttribute()->Name() +
                            "'; parameter tags take no attributes"});
      continue;
    }
    std::string value;
    if (!elementText(e, value)) {
      issues.push_back({fileName, line, key, "tag <" + key + "> must hold text, not nested elements"});
      continue;
    }
    std::string m = checkValue(*spec, value);
    if (!m.empty()) {
      issues.push_back({fileName, line, key, m});
      params.rejected_.insert(key);  // given, but unusable: not also "missing"
      continue;
    }
    params.values_[key] = Parameters::Value{trim(value), line, true};
    if (!spec->actedOn) ignoredGiven.push_back(key);
  }

  // Cross checks (list lengths...) only make sense once every tag parsed cleanly.
  params.validate(issues, options, /*crossChecks=*/issues.empty());
  if (!issues.empty()) {
    std::stable_sort(issues.begin(), issues.end(),
                     [](const ParseIssue& a, const ParseIssue& b) { return a.line < b.line; });
    throw ParseError(issues);
  }
  for (const auto& k : ignoredGiven)
    log::warning(fileName + ":" + std::to_string(params.line(k)) + ": tag <" + k +
                 "> is accepted for compatibility but ParticleSSM does not act on it yet");
  return params;
}

std::string readParameterFileText(const std::string& path, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw IOError(path + ": " + what + " does not exist");
  if (fs::is_directory(st)) throw IOError(path + ": is a directory, not a " + what);
  if (!fs::is_regular_file(st))
    throw IOError(path + ": " + what + " is not a regular file (" +
                  (fs::is_fifo(st) ? "a FIFO" : fs::is_character_file(st) || fs::is_block_file(st) ? "a device" : "a special file") +
                  ")");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw IOError(path + ": cannot read " + what);
  if (size > kMaxParameterFileBytes)
    throw IOError(path + ": " + what + " is " + std::to_string(size) + " bytes, more than the limit of " +
                  std::to_string(kMaxParameterFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot read " + what);
  // Read at most the limit, even if the file grows meanwhile.
  std::string text(std::size_t(size), '\0');
  in.read(text.data(), std::streamsize(size));
  text.resize(std::size_t(in.gcount()));
  return text;
}

Parameters parseParameterFile(const std::string& path, const ParameterTable& table, const ParseOptions& options) {
  return parseParameterText(readParameterFileText(path), path, table, options);
}

}  // namespace pssm
