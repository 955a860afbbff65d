#pragma once
// Helpers shared by the Groom tests: temporary folders, building pipelines from step names, and
// the boundary deviation measure of the done-when list.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/LU>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "SyntheticShapes.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Groom/Pipeline.h"
#include "pssm/Groom/StepCatalog.h"
#include "pssm/Groom/Surface.h"
#include "pssm/Image/LevelSet.h"

namespace pssm::test {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() /
           ("pssm-groom-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  std::size_t count() const {
    std::size_t n = 0;
    for (auto& e : std::filesystem::recursive_directory_iterator(path)) n += e.is_regular_file();
    return n;
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

/// A step with parameters given as key -> text.
inline std::unique_ptr<groom::Step> step(const std::string& name, const std::map<std::string, std::string>& values = {}) {
  const groom::StepInfo* info = groom::findStep(name);
  EXPECT_NE(info, nullptr) << name;
  Parameters p(info->table());
  for (const auto& [k, v] : values) p.set(k, v);
  return info->make(p);
}

/// Inputs seg<i>.nrrd written by write(path, subject), outputs out/seg<i>_DT.nrrd, report out/report.csv.
template <class Subject, class Write>
groom::GroomJob writeCohortOf(const TempDir& dir, const std::vector<Subject>& subjects, Write write) {
  groom::GroomJob job;
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    const std::string in = dir.file("seg" + std::to_string(i) + ".nrrd");
    write(in, subjects[i]);
    job.inputs.push_back(in);
    job.outputs.push_back(dir.file("out/seg" + std::to_string(i) + "_DT.nrrd"));
  }
  job.reportPath = dir.file("out/report.csv");
  return job;
}

/// Runs `p` on `job`, which must fail with exit code 2 and write nothing into `dir`; returns the message.
inline std::string failureOf(groom::Pipeline& p, const groom::GroomJob& job, const TempDir& dir) {
  const std::size_t before = dir.count();
  try {
    p.run(job);
  } catch (const Error& e) {
    EXPECT_EQ(dir.count(), before) << "outputs were written";
    EXPECT_EQ(exitCodeFor(e), 2);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

struct Deviation {
  double max = 0, mean = 0;
  std::size_t points = 0, outside = 0;
};

/// Distance, in units of `voxel`, between the zero level set of `groomed` (groomed space) and the
/// zero level set of `reference` (original space), measured both ways through T (groomed -> original).
inline Deviation boundaryDeviation(const FloatImage3* groomed, const Matrix4& T, const FloatImage3* reference,
                                   double voxel) {
  Deviation d;
  double sum = 0;
  auto visit = [&](const TriangleMesh& m, const Matrix4& map, const FloatImage3* field) {
    for (int i = 0; i < m.numVertices(); ++i) {
      const Eigen::Vector4d p(m.V(i, 0), m.V(i, 1), m.V(i, 2), 1.0);
      const Eigen::Vector4d q = map * p;
      const double x[3] = {q[0], q[1], q[2]};
      bool inside = false;
      const double v = interpolateAt<3>(field, x, &inside);
      if (!inside) {
        ++d.outside;
        continue;
      }
      const double e = std::abs(v) / voxel;
      d.max = std::max(d.max, e);
      sum += e;
      ++d.points;
    }
  };
  // reference boundary -> groomed field; groomed boundary -> reference field (as a distance)
  visit(groom::extractSurface(reference, 0.0), T.inverse(), groomed);
  auto refDistance = signedDistance<3>(reference, 0.0);
  visit(groom::extractSurface(groomed, 0.0), T, refDistance.GetPointer());
  d.mean = d.points ? sum / double(d.points) : 0.0;
  return d;
}

/// Largest |f(T x)| over the vertices x of the zero level set of `groomed`.
inline double analyticDeviation(const FloatImage3* groomed, const Matrix4& T, const Implicit& f) {
  const TriangleMesh m = groom::extractSurface(groomed, 0.0);
  double worst = 0;
  for (int i = 0; i < m.numVertices(); ++i) {
    const Eigen::Vector4d q = T * Eigen::Vector4d(m.V(i, 0), m.V(i, 1), m.V(i, 2), 1.0);
    worst = std::max(worst, std::abs(f(q[0], q[1], q[2])));
  }
  return worst;
}

/// V - E + F of a closed triangle mesh (2 for a sphere-like surface, 0 for a torus).
inline long eulerCharacteristic(const TriangleMesh& m) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  return long(m.numVertices()) - long(edges.size()) + long(m.numFaces());
}

}  // namespace pssm::test
