#include "pssm/IO/ParticleFile.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/CovariateFile.h"
#include "pssm/IO/Parameters.h"

namespace pssm {

static std::ifstream openInput(const std::string& path, bool binary = false) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IOError(path + ": file does not exist");
  std::ifstream in(path, binary ? std::ios::binary : std::ios::in);
  if (!in) throw IOError(path + ": cannot read file");
  return in;
}

// Why a token is not a usable coordinate: non-finite ("nan", "inf", 1e999) or not a number.
static std::string badNumberMessage(const std::string& tok) {
  const char* b = tok.data() + (tok.size() > 1 && (tok[0] == '+' || tok[0] == '-') ? 1 : 0);
  const char* e = tok.data() + tok.size();
  double v = 0;
  auto r = std::from_chars(b, e, v);
  if (r.ptr == e && (r.ec == std::errc::result_out_of_range || (r.ec == std::errc() && !std::isfinite(v))))
    return "non-finite coordinate '" + tok + "'";
  return "not a number: '" + tok + "'";
}

// The numbers of one line of a particle file (empty for a blank line); ParseError at file:line
// for a token that is not a finite number.
static std::vector<double> numbersOfLine(const std::string& path, int lineNo, const std::string& line) {
  std::istringstream ls(line);
  std::string tok;
  std::vector<double> row;
  while (ls >> tok) {
    double v;
    if (!parseDoubleStrict(tok, v)) throw ParseError(path, lineNo, "", badNumberMessage(tok));
    row.push_back(v);
  }
  return row;
}

PointMatrix readParticles(const std::string& path, int dim) {
  std::ifstream in = openInput(path);
  std::vector<double> values;
  std::string line;
  int lineNo = 0, rows = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    const std::vector<double> row = numbersOfLine(path, lineNo, line);
    if (row.empty()) continue;
    if (dim == 0) {
      if (row.size() != 2 && row.size() != 3)
        throw ParseError(path, lineNo, "", "expected 2 or 3 coordinates per line, got " + std::to_string(row.size()));
      dim = static_cast<int>(row.size());
    }
    if (static_cast<int>(row.size()) != dim)
      throw ParseError(path, lineNo, "", "expected " + std::to_string(dim) + " coordinates, got " +
                                             std::to_string(row.size()));
    values.insert(values.end(), row.begin(), row.end());
    ++rows;
  }
  if (rows == 0) throw ParseError(path, 0, "", "particle file holds no points");
  PointMatrix P(rows, dim);
  for (int i = 0; i < rows; ++i)
    for (int d = 0; d < dim; ++d) P(i, d) = values[size_t(i) * dim + d];
  return P;
}

void writeParticles(const std::string& path, const PointMatrix& points) {
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (Eigen::Index d = 0; d < points.cols(); ++d)
      if (!std::isfinite(points(i, d)))
        throw NumericalError(path + ": refusing to write non-finite coordinate of particle " + std::to_string(i));
  writeFileAtomically(path, [&](std::ostream& o) {
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      for (Eigen::Index d = 0; d < points.cols(); ++d) o << (d ? " " : "") << formatDouble(points(i, d));
      o << "\n";
    }
  });
}

std::vector<PointMatrix> readParticleSet(const std::vector<std::string>& paths, int dim) {
  std::vector<PointMatrix> out;
  for (const auto& p : paths) {
    out.push_back(readParticles(p, dim));
    if (dim == 0) dim = static_cast<int>(out.back().cols());
    if (out.back().rows() != out.front().rows())
      throw ParseError(p, 0, "", "has " + std::to_string(out.back().rows()) + " particles but '" + paths.front() +
                                     "' has " + std::to_string(out.front().rows()));
  }
  return out;
}

static bool isCsvPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".csv";
}

static std::vector<LandmarkRow> readLandmarkCsv(const std::string& path, std::ifstream& in) {
  std::vector<LandmarkRow> rows;
  std::string line;
  int lineNo = 0;
  int col[4] = {-1, -1, -1, -1};  // label, x, y, z
  std::size_t fields = 0;
  bool header = false;
  static const char* kNames[4] = {"label", "x", "y", "z"};
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> f = splitCsvFields(line);
    if (!header) {
      header = true;
      fields = f.size();
      for (std::size_t c = 0; c < f.size(); ++c) {
        std::string h = f[c];
        for (char& ch : h) ch = char(std::tolower(static_cast<unsigned char>(ch)));
        for (int k = 0; k < 4; ++k)
          if (h == kNames[k]) {
            if (col[k] >= 0) throw ParseError(path, lineNo, "", std::string("column '") + kNames[k] + "' appears twice");
            col[k] = int(c);
          }
      }
      for (int k = 0; k < 4; ++k)
        if (col[k] < 0)
          throw ParseError(path, lineNo, "", std::string("the header has no column '") + kNames[k] +
                                                 "' (a landmark CSV needs label, x, y, z)");
      continue;
    }
    if (f.size() != fields)
      throw ParseError(path, lineNo, "", std::to_string(f.size()) + " fields, the header has " + std::to_string(fields));
    LandmarkRow r;
    r.line = lineNo;
    r.label = f[std::size_t(col[0])];
    if (r.label.empty()) throw ParseError(path, lineNo, "", "empty landmark label");
    for (int k = 0; k < 3; ++k) {
      const std::string& tok = f[std::size_t(col[k + 1])];
      if (!parseDoubleStrict(tok, r.x[k])) throw ParseError(path, lineNo, "", badNumberMessage(tok));
    }
    rows.push_back(r);
  }
  if (!header) throw ParseError(path, 0, "", "empty landmark file (no header row)");
  return rows;
}

std::vector<LandmarkRow> readLandmarkFile(const std::string& path, const std::vector<std::string>& rowLabels) {
  std::ifstream in = openInput(path);
  std::vector<LandmarkRow> rows;
  if (isCsvPath(path)) {
    rows = readLandmarkCsv(path, in);
  } else {
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      const std::vector<double> v = numbersOfLine(path, lineNo, line);
      if (v.empty()) continue;
      if (v.size() != 3)
        throw ParseError(path, lineNo, "", "expected 3 coordinates, got " + std::to_string(v.size()));
      LandmarkRow r;
      r.line = lineNo;
      r.x = Vector3(v[0], v[1], v[2]);
      r.label = std::to_string(rows.size());
      rows.push_back(r);
    }
    if (!rowLabels.empty()) {
      if (rowLabels.size() != rows.size())
        throw ParseError(path, rows.empty() ? 0 : rows.back().line, "",
                         std::to_string(rows.size()) + " landmark points but <landmark_labels> has " +
                             std::to_string(rowLabels.size()) + " labels (one per point)");
      for (std::size_t i = 0; i < rows.size(); ++i) rows[i].label = rowLabels[i];
    }
  }
  if (rows.empty()) throw ParseError(path, 0, "", "landmark file holds no points");
  return rows;
}

std::vector<double> readFeatureFile(const std::string& path) {
  std::ifstream in = openInput(path, /*binary=*/true);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u32 = [&](std::size_t at) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + at);
    return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
  };
  if (bytes.size() < 4) throw ParseError(path, 0, "", "feature file shorter than its 4-byte vertex count");
  const std::uint64_t n = u32(0);
  if (bytes.size() != 4 + 4 * n)
    throw ParseError(path, 0, "", "feature file of " + std::to_string(bytes.size()) + " bytes; its count " +
                                      std::to_string(n) + " needs " + std::to_string(4 + 4 * n) +
                                      " (uint32 count, then one float32 per vertex)");
  std::vector<double> out(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint32_t w = u32(4 + 4 * i);
    float f;
    std::memcpy(&f, &w, sizeof f);
    if (!std::isfinite(f))
      throw ParseError(path, 0, "", "value " + std::to_string(i) + " is not a finite number");
    out[i] = double(f);
  }
  return out;
}

// A transform whose linear part is all zero maps every point to one point (an all-zero file
// gave all-zero world particles): refused, as are non-finite entries.
static void checkTransform(const Matrix4& T, const std::string& path, int line, const std::string& which) {
  if (!T.allFinite()) throw ParseError(path, line, "", which + " has non-finite entries");
  if (T.topLeftCorner<3, 3>().isZero(0))
    throw ParseError(path, line, "", which + " has an all-zero 3x3 part (it would map every point to one point)");
}

std::vector<Matrix4> readTransformFile(const std::string& path) {
  std::ifstream in = openInput(path, true);
  std::int32_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || n < 0 || n > 10000000) throw ParseError(path, 0, "", "not a transform file (bad count)");
  // the declared count against the file's size, before allocating for it
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  in.seekg(sizeof n);
  const std::uint64_t need = sizeof n + std::uint64_t(n) * 16 * sizeof(double);
  if (size < need)
    throw ParseError(path, 0, "", "transform file is truncated: it declares " + std::to_string(n) + " transforms (" +
                                      std::to_string(need) + " bytes) but has " + std::to_string(size) + " bytes");
  std::vector<Matrix4> out(n);
  int k = 0;
  for (auto& T : out) {
    double v[16];
    in.read(reinterpret_cast<char*>(v), sizeof v);
    if (!in) throw ParseError(path, 0, "", "transform file is truncated");
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = v[r * 4 + c];
    checkTransform(T, path, 0, "transform " + std::to_string(k++));
  }
  if (in.peek() != std::char_traits<char>::eof())
    throw ParseError(path, 0, "", "transform file has data after its " + std::to_string(n) + " transforms");
  return out;
}

void writeTransformFile(const std::string& path, const std::vector<Matrix4>& transforms) {
  writeFileAtomically(
      path,
      [&](std::ostream& o) {
        std::int32_t n = static_cast<std::int32_t>(transforms.size());
        o.write(reinterpret_cast<const char*>(&n), sizeof n);
        for (const auto& T : transforms) {
          double v[16];
          for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) v[r * 4 + c] = T(r, c);
          o.write(reinterpret_cast<const char*>(v), sizeof v);
        }
      },
      true);
}

Matrix4 readTransformText(const std::string& path) {
  PointMatrix m = readParticles(path, 4);
  if (m.rows() != 4) throw ParseError(path, 0, "", "a transform file holds 4 rows of 4 numbers");
  const Matrix4 T(m);
  checkTransform(T, path, 0, "the transform");
  return T;
}

void writeTransformText(const std::string& path, const Matrix4& T) {
  writeFileAtomically(path, [&](std::ostream& o) {
    for (int r = 0; r < 4; ++r)
      o << formatDouble(T(r, 0)) << " " << formatDouble(T(r, 1)) << " " << formatDouble(T(r, 2)) << " "
        << formatDouble(T(r, 3)) << "\n";
  });
}

}  // namespace pssm
