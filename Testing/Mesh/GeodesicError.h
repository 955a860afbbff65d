#pragma once
// Error statistics of a distance field against a reference (tests and benchmarks of Libs/Mesh).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "pssm/Common/TriangleMesh.h"

namespace pssm::testing {

struct ErrorStats {
  double mean = 0, max = 0, meanSigned = 0;
  int count = 0;
};

/// Relative error |d - ref| / ref over vertices whose reference lies in (lo, hi).
inline ErrorStats relativeError(const std::vector<double>& d, const std::vector<double>& ref, double lo, double hi) {
  ErrorStats s;
  double sum = 0, sumSigned = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    const double e = ref[i];
    if (!(e > lo && e < hi)) continue;
    const double r = (d[i] - e) / e;
    sum += std::abs(r);
    sumSigned += r;
    s.max = std::max(s.max, std::abs(r));
    ++s.count;
  }
  if (s.count) {
    s.mean = sum / s.count;
    s.meanSigned = sumSigned / s.count;
  }
  return s;
}

/// Great-circle distance on a sphere centred at the origin: r * angle between the directions.
inline std::vector<double> greatCircleDistances(const TriangleMesh& m, const Eigen::Vector3d& p, double radius) {
  std::vector<double> d(m.numVertices());
  const Eigen::Vector3d u = p.normalized();
  for (int i = 0; i < m.numVertices(); ++i) {
    const Eigen::Vector3d w = m.V.row(i).transpose().normalized();
    d[i] = radius * std::atan2(u.cross(w).norm(), u.dot(w));
  }
  return d;
}

}  // namespace pssm::testing
