// The structural check of a PLY file before VTK reads it. VTK's PLY reader aborts the process
// on a truncated binary body or a non-number in an ASCII body, and allocates whatever the
// header declares; this walks the header and every element of the body without building
// anything, so a bad file is a ParseError naming the file (and the line, for ASCII) instead.
#include "PlyCheck.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Memory.h"
#include "pssm/IO/Parameters.h"

namespace pssm::detail {

namespace {

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct ScalarType {
  int bytes = 0;
  bool integer = false;
  bool isSigned = false;
};

bool scalarType(const std::string& name, ScalarType& t) {
  struct Entry {
    const char* a;
    const char* b;
    ScalarType t;
  };
  static const Entry table[] = {
      {"char", "int8", {1, true, true}},       {"uchar", "uint8", {1, true, false}},
      {"short", "int16", {2, true, true}},     {"ushort", "uint16", {2, true, false}},
      {"int", "int32", {4, true, true}},       {"uint", "uint32", {4, true, false}},
      {"float", "float32", {4, false, true}},  {"double", "float64", {8, false, true}},
  };
  for (const auto& e : table)
    if (name == e.a || name == e.b) return t = e.t, true;
  return false;
}

struct Property {
  std::string name;
  bool list = false;
  ScalarType count, value;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  int line = 0;
  std::vector<Property> properties;
  bool fixedSize() const {
    for (const auto& p : properties)
      if (p.list) return false;
    return true;
  }
  std::uint64_t fixedBytes() const {
    std::uint64_t b = 0;
    for (const auto& p : properties) b += std::uint64_t(p.value.bytes);
    return b;
  }
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  std::string w;
  while (s >> w) out.push_back(w);
  return out;
}

// The longest header line and header ParticleSSM reads; real headers are a few hundred bytes.
constexpr std::size_t kMaxHeaderBytes = 1 << 20;
// The longest polygon a face list may declare.
constexpr std::uint64_t kMaxListLength = 1 << 20;

bool isVertexIndexList(const Element& e, const Property& p) {
  return e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

class BinaryBody {
public:
  BinaryBody(std::istream& in, const std::string& path, Format f, std::uint64_t size)
      : in_(in), path_(path), big_(f == Format::BinaryBig), size_(size) {}

  void skipFixed(const Element& e) {
    const std::uint64_t need = e.count * e.fixedBytes();
    const std::uint64_t at = std::uint64_t(in_.tellg());
    if (e.fixedBytes() != 0 && e.count > (size_ - at) / e.fixedBytes())
      throw IOError(path_ + ": truncated PLY file: element '" + e.name + "' (" + std::to_string(e.count) +
                    " declared on line " + std::to_string(e.line) + ") needs " + std::to_string(need) +
                    " bytes from byte " + std::to_string(at) + " but the file has " + std::to_string(size_ - at) +
                    " left");
    in_.seekg(std::streamoff(at + need));
  }

  // Returns the scalar's value as a double (integers exactly up to 2^53).
  double read(const ScalarType& t, const Element& e, std::uint64_t item) {
    unsigned char b[8];
    if (!in_.read(reinterpret_cast<char*>(b), t.bytes))
      throw IOError(path_ + ": truncated PLY file: element '" + e.name + "' " + std::to_string(item) + " of " +
                    std::to_string(e.count) + " (declared on line " + std::to_string(e.line) +
                    ") ends past the end of the file");
    std::uint64_t u = 0;
    for (int i = 0; i < t.bytes; ++i) {
      const int k = big_ ? i : t.bytes - 1 - i;
      u = (u << 8) | b[k];
    }
    if (!t.integer) {
      if (t.bytes == 4) {
        const auto bits = std::uint32_t(u);
        float f;
        std::memcpy(&f, &bits, 4);
        return f;
      }
      double d;
      std::memcpy(&d, &u, 8);
      return d;
    }
    if (t.isSigned && (u >> (8 * t.bytes - 1)) & 1) return double(std::int64_t(u) - (std::int64_t(1) << (8 * t.bytes)));
    return double(u);
  }

private:
  std::istream& in_;
  const std::string& path_;
  bool big_;
  std::uint64_t size_;
};

void checkListLength(double n, const std::string& where, const Element& e, const Property& p) {
  if (n < 0 || double(std::uint64_t(n)) != n || std::uint64_t(n) > kMaxListLength)
    throw ParseError("", 0, "", where + "element '" + e.name + "' property '" + p.name + "': bad list length " +
                                    formatDouble(n));
}

void checkIndex(double v, std::uint64_t vertices, const std::string& where, const Element& e) {
  if (v < 0 || v >= double(vertices) || double(std::int64_t(v)) != v)
    throw ParseError("", 0, "", where + "element '" + e.name + "': vertex index " + formatDouble(v) +
                                    " out of range (the file has " + std::to_string(vertices) + " vertices)");
}

}  // namespace

void checkPlyFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot read mesh");
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  in.seekg(0);

  // ---- header
  std::vector<Element> elements;
  Format format = Format::Ascii;
  bool haveFormat = false, ended = false;
  int lineNo = 0;
  std::string line;
  std::size_t headerBytes = 0;
  auto fail = [&](const std::string& m) { throw ParseError(path, lineNo, "", m); };
  while (!ended && std::getline(in, line)) {
    ++lineNo;
    headerBytes += line.size() + 1;
    if (headerBytes > kMaxHeaderBytes) fail("PLY header longer than " + std::to_string(kMaxHeaderBytes) + " bytes");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto w = words(line);
    if (lineNo == 1) {
      if (w.size() != 1 || w[0] != "ply") fail("not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3) fail("malformed PLY format line");
      if (w[1] == "ascii") format = Format::Ascii;
      else if (w[1] == "binary_little_endian") format = Format::BinaryLittle;
      else if (w[1] == "binary_big_endian") format = Format::BinaryBig;
      else fail("unknown PLY format '" + w[1] + "'");
      haveFormat = true;
    } else if (w[0] == "element") {
      long long n = 0;
      if (w.size() != 3 || !parseIntStrict(w[2], n) || n < 0) fail("malformed PLY element line '" + line + "'");
      elements.push_back({w[1], std::uint64_t(n), lineNo, {}});
    } else if (w[0] == "property") {
      if (elements.empty()) fail("PLY property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        if (!scalarType(w[2], p.count) || !p.count.integer || !scalarType(w[3], p.value))
          fail("unknown PLY list property types '" + w[2] + " " + w[3] + "'");
        p.name = w[4];
      } else if (w.size() == 3) {
        if (!scalarType(w[1], p.value)) fail("unknown PLY property type '" + w[1] + "'");
        p.name = w[2];
      } else {
        fail("malformed PLY property line '" + line + "'");
      }
      elements.back().properties.push_back(p);
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      fail("unknown PLY header line '" + line + "'");
    }
  }
  if (!ended) fail("PLY header has no end_header");
  if (!haveFormat) fail("PLY header has no format line");

  // Declared counts against the bytes left: each binary item takes at least its fixed-size
  // properties and list counts, each ASCII value at least a digit and a separator.
  const std::uint64_t bodyBytes = size - std::uint64_t(in.tellg());
  double least = 0;
  for (const auto& e : elements) {
    std::uint64_t perItem = 0;
    for (const auto& p : e.properties)
      perItem += format == Format::Ascii ? 2 : std::uint64_t(p.list ? p.count.bytes : p.value.bytes);
    least += double(e.count) * double(perItem);
  }
  if (least > double(bodyBytes)) {
    std::string declared;
    for (const auto& e : elements)
      declared += (declared.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
    throw ParseError(path, lineNo, "", "PLY header declares " + declared + " (at least " + formatDouble(least) +
                                           " bytes) but the file holds only " + std::to_string(bodyBytes) +
                                           " bytes after the header");
  }

  std::uint64_t vertices = 0;
  for (const auto& e : elements)
    if (e.name == "vertex") vertices = e.count;
  // What reading allocates: VTK's points (3 floats) and triangle cells (offset + 3 ids, 8 bytes
  // each), then TriangleMesh's copy (3 doubles per vertex, 3 ints per face).
  double estimate = 0;
  for (const auto& e : elements)
    estimate += double(e.count) * (e.name == "vertex" ? 3 * 4 + 3 * 8 : e.name == "face" ? 4 * 8 + 3 * 4 : 0);
  ensureMemoryFits(estimate, path + " (PLY header: " + std::to_string(vertices) + " vertices)");

  // ---- body
  if (format != Format::Ascii) {
    BinaryBody body(in, path, format, size);
    for (const auto& e : elements) {
      // Only the face lists need reading; everything else is checked against the file size.
      bool needRead = !e.fixedSize();
      if (!needRead) {
        body.skipFixed(e);
        continue;
      }
      for (std::uint64_t i = 0; i < e.count; ++i)
        for (const auto& p : e.properties) {
          if (!p.list) {
            body.read(p.value, e, i);
            continue;
          }
          const double n = body.read(p.count, e, i);
          const std::string where = "PLY " + e.name + " " + std::to_string(i) + ": ";
          try {
            checkListLength(n, where, e, p);
            for (std::uint64_t k = 0; k < std::uint64_t(n); ++k) {
              const double v = body.read(p.value, e, i);
              if (isVertexIndexList(e, p)) checkIndex(v, vertices, where, e);
            }
          } catch (const ParseError& err) {
            throw ParseError(path, 0, "", err.issues().front().message);
          }
        }
    }
    return;
  }
  for (const auto& e : elements) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      std::vector<std::string> w;
      while (w.empty()) {
        if (!std::getline(in, line))
          throw ParseError(path, lineNo, "",
                           "truncated PLY file: element '" + e.name + "' " + std::to_string(i) + " of " +
                               std::to_string(e.count) + " (declared on line " + std::to_string(e.line) +
                               ") is missing");
        ++lineNo;
        w = words(line);
      }
      std::size_t k = 0;
      auto number = [&](const ScalarType& t, const std::string& prop) -> double {
        if (k >= w.size()) fail("element '" + e.name + "' has too few values for property '" + prop + "'");
        const std::string& tok = w[k++];
        double v = 0;
        long long iv = 0;
        if (t.integer ? !parseIntStrict(tok, iv) : !parseDoubleStrict(tok, v))
          fail("element '" + e.name + "' property '" + prop + "': '" + tok + "' is not " +
               (t.integer ? "an integer" : "a finite number"));
        return t.integer ? double(iv) : v;
      };
      for (const auto& p : e.properties) {
        if (!p.list) {
          number(p.value, p.name);
          continue;
        }
        const double n = number(p.count, p.name);
        try {
          checkListLength(n, "", e, p);
          for (std::uint64_t j = 0; j < std::uint64_t(n); ++j) {
            const double v = number(p.value, p.name);
            if (isVertexIndexList(e, p)) checkIndex(v, vertices, "", e);
          }
        } catch (const ParseError& err) {
          if (!err.file().empty()) throw;
          fail(err.issues().front().message);
        }
      }
      if (k != w.size())
        fail("element '" + e.name + "' has " + std::to_string(w.size()) + " values, expected " + std::to_string(k));
    }
  }
}

}  // namespace pssm::detail
