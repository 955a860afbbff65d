// Particle files (.particles, .lpts, .wpts) and the transform formats.
#include "pssm/IO/ParticleFile.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "TempDir.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

using test::readAll;
using test::TempDir;

namespace {
PointMatrix randomPoints(int n, int dim, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  PointMatrix P(n, dim);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) {
      // awkward values: random mantissas over many exponents, signs, tiny and huge
      double u = double(rng() >> 11) * 0x1.0p-53;
      int e = int(rng() % 40) - 20;
      P(i, d) = std::ldexp(u, e) * ((rng() & 1) ? -1.0 : 1.0) * 37.0;
    }
  return P;
}

bool bitwiseEqual(const PointMatrix& a, const PointMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

ParseError readFails(const std::string& path, int dim) {
  try {
    readParticles(path, dim);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << path << " was accepted";
  return ParseError("", 0, "", "");
}
}  // namespace

TEST(ParticleFile, RoundTripIsBitwiseIn3DAnd2D) {
  TempDir dir;
  for (int dim : {3, 2}) {
    PointMatrix P = randomPoints(257, dim, 11 + dim);
    P(0, 0) = 0.1;
    P(1, 0) = -0.0;
    P(2, 0) = 5e-324;  // smallest denormal
    P(3, 0) = 1.7976931348623157e308;
    const std::string f = dir.file("p" + std::to_string(dim) + ".particles");
    writeParticles(f, P);
    PointMatrix Q = readParticles(f, dim);
    EXPECT_TRUE(bitwiseEqual(P, Q)) << dim;
    EXPECT_TRUE(std::signbit(Q(1, 0)));
    PointMatrix R = readParticles(f, 0);  // dimension inferred
    EXPECT_EQ(R.cols(), dim);
    EXPECT_TRUE(bitwiseEqual(P, R));
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"p2.particles", "p3.particles"}));  // no temporaries
}

TEST(ParticleFile, WrittenLayoutIsOnePointPerLineNoHeader) {
  TempDir dir;
  PointMatrix P(2, 3);
  P << 1, 2.5, -3, 0.1, 0, 1e-7;
  writeParticles(dir.file("a.particles"), P);
  EXPECT_EQ(readAll(dir.file("a.particles")), "1 2.5 -3\n0.1 0 1e-07\n");
}

TEST(ParticleFile, ReadsReferenceLayoutWithTrailingSpacesAndOldExtensions) {
  TempDir dir;
  // the reference writes "x y z " (trailing space); .lpts/.wpts share the layout
  const std::string text = "1.5 -2 3 \n4 5e-1 6 \n\n7 8 9\t\n";
  for (const char* name : {"s_world.particles", "torus.00.lpts", "torus.00.wpts"}) {
    PointMatrix P = readParticles(dir.write(name, text), 3);
    ASSERT_EQ(P.rows(), 3) << name;
    EXPECT_EQ(P(0, 0), 1.5);
    EXPECT_EQ(P(1, 1), 0.5);
    EXPECT_EQ(P(2, 2), 9.0);
  }
}

TEST(ParticleFile, RejectsNonFiniteWithFileAndLine) {
  TempDir dir;
  for (const char* bad : {"nan", "-nan", "NaN", "inf", "-inf", "Infinity", "1e999"}) {
    const std::string f = dir.write("bad.particles", std::string("1 2 3\n4 5 ") + bad + "\n");
    ParseError e = readFails(f, 3);
    EXPECT_EQ(e.line(), 2) << bad;
    EXPECT_EQ(std::string(e.what()), f + ":2: non-finite coordinate '" + bad + "'") << bad;
  }
}

TEST(ParticleFile, RejectsNonNumbers) {
  TempDir dir;
  const std::string f = dir.write("bad.particles", "1 2 3\n\n1,5 2 3\n");
  EXPECT_EQ(std::string(readFails(f, 3).what()), f + ":3: not a number: '1,5'");
}

TEST(ParticleFile, RejectsRaggedLines) {
  TempDir dir;
  const std::string f = dir.write("ragged.particles", "1 2 3\n4 5 6\n7 8\n");
  ParseError e = readFails(f, 3);
  EXPECT_EQ(std::string(e.what()), f + ":3: expected 3 coordinates, got 2");
  // inferred dimension: the first line decides, a later line disagrees
  EXPECT_EQ(std::string(readFails(f, 0).what()), f + ":3: expected 3 coordinates, got 2");
}

TEST(ParticleFile, RejectsWrongDimension) {
  TempDir dir;
  const std::string f2 = dir.write("flat.particles", "1 2\n3 4\n");
  EXPECT_EQ(std::string(readFails(f2, 3).what()), f2 + ":1: expected 3 coordinates, got 2");
  const std::string f4 = dir.write("four.particles", "1 2 3 4\n");
  EXPECT_EQ(std::string(readFails(f4, 0).what()), f4 + ":1: expected 2 or 3 coordinates per line, got 4");
}

TEST(ParticleFile, EmptyAndMissingFiles) {
  TempDir dir;
  const std::string f = dir.write("empty.particles", "\n \n");
  EXPECT_EQ(std::string(readFails(f, 3).what()), f + ": particle file holds no points");
  EXPECT_THROW(readParticles(dir.file("none.particles")), IOError);
}

TEST(ParticleFile, RefusesToWriteNonFinite) {
  TempDir dir;
  PointMatrix P = PointMatrix::Zero(3, 3);
  P(2, 1) = std::nan("");
  EXPECT_THROW(writeParticles(dir.file("x.particles"), P), NumericalError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ParticleFile, SetRequiresEqualCounts) {
  TempDir dir;
  const std::string a = dir.write("a.particles", "1 2 3\n4 5 6\n");
  const std::string b = dir.write("b.particles", "1 2 3\n");
  EXPECT_EQ(readParticleSet({a, a}).size(), 2u);
  try {
    readParticleSet({a, b});
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), b + ": has 1 particles but '" + a + "' has 2");
  }
}

TEST(TransformFile, BinaryRoundTripIsBitwise) {
  TempDir dir;
  std::vector<Matrix4> T(3);
  std::mt19937_64 rng(3);
  for (auto& M : T)
    for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = double(rng()) / double(rng() | 1) - 0.5;
  writeTransformFile(dir.file("t.transform"), T);
  auto back = readTransformFile(dir.file("t.transform"));
  ASSERT_EQ(back.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(std::memcmp(T[k].data(), back[k].data(), sizeof(double) * 16), 0);
  EXPECT_TRUE(readTransformFile(dir.file("t.transform")).size() == 3);
  writeTransformFile(dir.file("none.transform"), {});
  EXPECT_TRUE(readTransformFile(dir.file("none.transform")).empty());
}

TEST(TransformFile, BinaryLayoutIsCountThenRowMajorDoubles) {
  TempDir dir;
  Matrix4 M = Matrix4::Identity();
  M(0, 3) = 7.5;  // translation x: row 0, column 3
  M(1, 0) = -2.0;
  writeTransformFile(dir.file("t.transform"), {M});
  const std::string bytes = readAll(dir.file("t.transform"));
  ASSERT_EQ(bytes.size(), 4u + 16u * 8u);
  std::int32_t n;
  std::memcpy(&n, bytes.data(), 4);
  EXPECT_EQ(n, 1);
  double v[16];
  std::memcpy(v, bytes.data() + 4, sizeof v);
  EXPECT_EQ(v[3], 7.5);
  EXPECT_EQ(v[4], -2.0);
  EXPECT_EQ(v[0], 1.0);
  EXPECT_EQ(v[15], 1.0);
}

TEST(TransformFile, BinaryRejectsTruncatedAndTrailingData) {
  TempDir dir;
  writeTransformFile(dir.file("t.transform"), {Matrix4::Identity(), Matrix4::Identity()});
  const std::string bytes = readAll(dir.file("t.transform"));
  dir.write("short.transform", bytes.substr(0, bytes.size() - 8));
  dir.write("long.transform", bytes + "x");
  dir.write("neg.transform", std::string("\xff\xff\xff\xff", 4));
  EXPECT_THROW(readTransformFile(dir.file("short.transform")), ParseError);
  EXPECT_THROW(readTransformFile(dir.file("long.transform")), ParseError);
  EXPECT_THROW(readTransformFile(dir.file("neg.transform")), ParseError);
  EXPECT_THROW(readTransformFile(dir.file("missing.transform")), IOError);
}

TEST(TransformFile, TextRoundTripAndLayout) {
  TempDir dir;
  Matrix4 M;
  M << 0.1, 0.2, 0.3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0, 0, 0, 1;
  writeTransformText(dir.file("t.txt"), M);
  Matrix4 back = readTransformText(dir.file("t.txt"));
  EXPECT_EQ(std::memcmp(M.data(), back.data(), sizeof(double) * 16), 0);
  const std::string text = readAll(dir.file("t.txt"));
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);
  EXPECT_EQ(text.substr(text.size() - 8), "0 0 0 1\n");
  const std::string three = dir.write("three.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n");
  EXPECT_THROW(readTransformText(three), ParseError);
  const std::string ragged = dir.write("ragged.txt", "1 0 0 0\n0 1 0\n0 0 1 0\n0 0 0 1\n");
  try {
    readTransformText(ragged);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

// Issue 15: an all-zero transform gave all-zero world particles; a huge declared count was allocated.
TEST(TransformFile, SingularTransformsAreRefusedNamingTheFile) {
  TempDir dir;
  writeTransformFile(dir.file("z.transform"), {Matrix4::Identity(), Matrix4::Zero()});
  try {
    readTransformFile(dir.file("z.transform"));
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("z.transform") + ": transform 1 has an all-zero 3x3 part (it would map every "
                                                                "point to one point)");
  }
  const std::string t = dir.write("z.txt", "0 0 0 0\n0 0 0 0\n0 0 0 0\n0 0 0 1\n");
  EXPECT_THROW(readTransformText(t), ParseError);
  Matrix4 scaled = Matrix4::Identity() * 1e-3;  // small but regular
  scaled(3, 3) = 1;
  writeTransformText(dir.file("s.txt"), scaled);
  EXPECT_EQ(readTransformText(dir.file("s.txt")), scaled);
}

TEST(TransformFile, DeclaredCountBeyondTheFileIsRefusedBeforeAllocating) {
  TempDir dir;
  const std::int32_t n = 9999999;
  dir.write("big.transform", std::string(reinterpret_cast<const char*>(&n), 4));
  try {
    readTransformFile(dir.file("big.transform"));
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("transform file is truncated: it declares 9999999 transforms (1279999876 bytes) "
                                         "but has 4 bytes"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace pssm
