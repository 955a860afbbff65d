#include "pssm/IO/ParticleFile.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"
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

PointMatrix readParticles(const std::string& path, int dim) {
  std::ifstream in = openInput(path);
  std::vector<double> values;
  std::string line;
  int lineNo = 0, rows = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream ls(line);
    std::string tok;
    std::vector<double> row;
    while (ls >> tok) {
      double v;
      if (!parseDoubleStrict(tok, v)) throw ParseError(path, lineNo, "", badNumberMessage(tok));
      row.push_back(v);
    }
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
