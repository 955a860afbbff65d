#include "pssm/Optimize/Checkpoint.h"

#include <cstdint>
#include <fstream>
#include <sstream>

#include "pssm/Common/AtomicFile.h"
#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
const char kMagic[8] = {'P', 'S', 'S', 'M', 'C', 'K', 'P', '1'};

struct Writer {
  std::ostream& o;
  void i64(std::int64_t v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
  void f64(double v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
  void str(const std::string& s) {
    i64(std::int64_t(s.size()));
    o.write(s.data(), std::streamsize(s.size()));
  }
  void vec(const std::vector<double>& v) {
    i64(std::int64_t(v.size()));
    for (double x : v) f64(x);
  }
  void mat(const Matrix& m) {
    i64(m.rows());
    i64(m.cols());
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r) f64(m(r, c));
  }
};

struct Reader {
  std::istream& in;
  const std::string& path;
  std::int64_t i64() {
    std::int64_t v = 0;
    if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) fail();
    return v;
  }
  double f64() {
    double v = 0;
    if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) fail();
    return v;
  }
  std::int64_t count() {
    std::int64_t n = i64();
    if (n < 0 || n > (std::int64_t(1) << 40)) fail();
    return n;
  }
  std::string str() {
    std::string s(std::size_t(count()), '\0');
    if (!s.empty() && !in.read(&s[0], std::streamsize(s.size()))) fail();
    return s;
  }
  std::vector<double> vec() {
    std::vector<double> v(static_cast<std::size_t>(count()));
    for (auto& x : v) x = f64();
    return v;
  }
  Matrix mat() {
    const auto r = count(), c = count();
    Matrix m(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) m(i, j) = f64();
    return m;
  }
  [[noreturn]] void fail() { throw ParseError(path, 0, "", "checkpoint is truncated or corrupt"); }
};
}  // namespace

void writeCheckpoint(const std::string& path, const CheckpointData& d) {
  writeFileAtomically(
      path,
      [&](std::ostream& o) {
        Writer w{o};
        o.write(kMagic, sizeof kMagic);
        w.str(d.parametersXml);
        w.i64(d.dimension);
        w.i64(d.phaseIndex);
        w.i64(d.totalIterations);
        w.i64(std::int64_t(d.counts.size()));
        for (int c : d.counts) w.i64(c);
        w.i64(std::int64_t(d.positions.size()));
        for (const auto& m : d.positions) w.mat(m);
        w.i64(std::int64_t(d.sigma.size()));
        for (std::size_t k = 0; k < d.sigma.size(); ++k) {
          w.vec(d.sigma[k]);
          w.vec(d.timeStep[k]);
        }
        w.vec(d.maxTime);
        w.vec(d.minTime);
        w.vec(d.curvatureLow);
        w.vec(d.curvatureHigh);
        w.f64(d.previousEnergy);
        w.i64(d.havePreviousEnergy);
        w.i64(d.saturation);
        w.i64(d.iteration);
        w.i64(std::int64_t(d.procrustes.size()));
        for (const auto& m : d.procrustes) w.mat(m);
        w.i64(std::int64_t(d.logRows.size()));
        for (const auto& r : d.logRows) w.str(r);
        w.vec(d.phaseSeconds);
        w.vec(d.phaseCoverage);
        w.vec(d.phaseCoverageMean);
        w.i64(std::int64_t(d.fixedParticles.size()));
        for (const auto& f : d.fixedParticles) {
          w.i64(std::int64_t(f.size()));
          for (int i : f) w.i64(i);
        }
        w.i64(std::int64_t(d.fixedDomains.size()));
        for (int i : d.fixedDomains) w.i64(i);
        w.i64(d.procrustesNotConverged);
        w.str(d.procrustesNotConvergedPhase);
        w.vec(d.shapeModelState);
      },
      /*binary=*/true);
}

CheckpointData readCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path + ": cannot read checkpoint (run without --resume first)");
  char magic[8];
  if (!in.read(magic, sizeof magic) || !std::equal(magic, magic + 8, kMagic))
    throw ParseError(path, 0, "", "not a ParticleSSM checkpoint");
  Reader r{in, path};
  CheckpointData d;
  d.parametersXml = r.str();
  d.dimension = int(r.i64());
  d.phaseIndex = int(r.i64());
  d.totalIterations = long(r.i64());
  d.counts.resize(std::size_t(r.count()));
  for (auto& c : d.counts) c = int(r.i64());
  d.positions.resize(std::size_t(r.count()));
  for (auto& m : d.positions) m = r.mat();
  const auto nd = std::size_t(r.count());
  d.sigma.resize(nd);
  d.timeStep.resize(nd);
  for (std::size_t k = 0; k < nd; ++k) {
    d.sigma[k] = r.vec();
    d.timeStep[k] = r.vec();
  }
  d.maxTime = r.vec();
  d.minTime = r.vec();
  d.curvatureLow = r.vec();
  d.curvatureHigh = r.vec();
  d.previousEnergy = r.f64();
  d.havePreviousEnergy = int(r.i64());
  d.saturation = int(r.i64());
  d.iteration = int(r.i64());
  d.procrustes.resize(std::size_t(r.count()));
  for (auto& m : d.procrustes) m = r.mat();
  d.logRows.resize(std::size_t(r.count()));
  for (auto& s : d.logRows) s = r.str();
  d.phaseSeconds = r.vec();
  if (in.peek() != std::char_traits<char>::eof()) {  // written since the coverage report
    d.phaseCoverage = r.vec();
    d.phaseCoverageMean = r.vec();
  }
  if (in.peek() != std::char_traits<char>::eof()) {  // written since fixed flags and statuses
    d.fixedParticles.resize(std::size_t(r.count()));
    for (auto& f : d.fixedParticles) {
      f.resize(std::size_t(r.count()));
      for (auto& i : f) i = int(r.i64());
    }
    d.fixedDomains.resize(std::size_t(r.count()));
    for (auto& i : d.fixedDomains) i = int(r.i64());
    d.procrustesNotConverged = long(r.i64());
    d.procrustesNotConvergedPhase = r.str();
  }
  if (in.peek() != std::char_traits<char>::eof()) d.shapeModelState = r.vec();  // since warm-started EM
  return d;
}

}  // namespace pssm
