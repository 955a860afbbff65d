#include "MeshShapes.h"

#include <array>
#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Geometry>

namespace pssm::testing {

namespace {
constexpr double kPi = 3.14159265358979323846;

TriangleMesh fromLists(const std::vector<Eigen::Vector3d>& V, const std::vector<std::array<int, 3>>& F) {
  TriangleMesh m;
  m.V.resize(static_cast<int>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<int>(i)) = V[i].transpose();
  m.F.resize(static_cast<int>(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f)
    for (int k = 0; k < 3; ++k) m.F(static_cast<int>(f), k) = F[f][k];
  return m;
}
}  // namespace

double uniform01(uint64_t& s) {
  // splitmix64
  uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

TriangleMesh icosphere(int n, double radius) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  const std::vector<Eigen::Vector3d> ico = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                            {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int icoF[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                           {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                           {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  std::map<std::pair<int, int>, int> edgeId;
  for (const auto& f : icoF)
    for (int k = 0; k < 3; ++k) {
      int u = f[k], w = f[(k + 1) % 3];
      edgeId.emplace(std::make_pair(std::min(u, w), std::max(u, w)), static_cast<int>(edgeId.size()));
    }
  const int nInterior = (n - 1) * (n - 2) / 2;
  std::vector<Eigen::Vector3d> V(12 + 30 * (n - 1) + 20 * nInterior);
  for (int i = 0; i < 12; ++i) V[i] = ico[i];
  for (const auto& [e, id] : edgeId)
    for (int s = 1; s < n; ++s) V[12 + id * (n - 1) + s - 1] = ico[e.first] + (ico[e.second] - ico[e.first]) * s / n;
  auto edgeVertex = [&](int u, int w, int s) {  // s steps from u towards w
    const int id = edgeId.at({std::min(u, w), std::max(u, w)});
    return 12 + id * (n - 1) + (u < w ? s - 1 : n - 1 - s);
  };
  std::vector<std::array<int, 3>> F;
  F.reserve(20 * n * n);
  const int interiorBase = 12 + 30 * (n - 1);
  for (int f = 0; f < 20; ++f) {
    const int a = icoF[f][0], b = icoF[f][1], c = icoF[f][2];
    std::vector<int> local((n + 1) * (n + 1), -1);
    int next = interiorBase + f * nInterior;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        int idx;
        if (i == 0 && j == 0) idx = a;
        else if (i == n) idx = b;
        else if (j == n) idx = c;
        else if (j == 0) idx = edgeVertex(a, b, i);
        else if (i == 0) idx = edgeVertex(a, c, j);
        else if (i + j == n) idx = edgeVertex(b, c, j);
        else {
          idx = next++;
          V[idx] = ico[a] + (ico[b] - ico[a]) * i / n + (ico[c] - ico[a]) * j / n;
        }
        local[i * (n + 1) + j] = idx;
      }
    auto L = [&](int i, int j) { return local[i * (n + 1) + j]; };
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        F.push_back({L(i, j), L(i + 1, j), L(i, j + 1)});
        if (i + j < n - 1) F.push_back({L(i + 1, j), L(i + 1, j + 1), L(i, j + 1)});
      }
  }
  for (auto& v : V) v = v.normalized() * radius;
  return fromLists(V, F);
}

TriangleMesh jitteredSphere(int n, double amount, uint64_t seed, double radius) {
  TriangleMesh m = icosphere(n, radius);
  const double h = radius * 1.1 / n;  // about the mean edge length of icosphere(n)
  for (int i = 0; i < m.numVertices(); ++i) {
    Eigen::Vector3d p = m.V.row(i).transpose();
    Eigen::Vector3d nrm = p.normalized();
    Eigen::Vector3d t1 = nrm.unitOrthogonal(), t2 = nrm.cross(t1);
    const double ang = 2 * kPi * uniform01(seed), r = amount * h * std::sqrt(uniform01(seed));
    p += r * (std::cos(ang) * t1 + std::sin(ang) * t2);
    m.V.row(i) = (p.normalized() * radius).transpose();
  }
  return m;
}

TriangleMesh uvSphere(int nlat, int nlon, double radius) {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
  V.emplace_back(0, 0, radius);
  for (int i = 1; i <= nlat; ++i) {
    const double th = kPi * i / (nlat + 1);
    for (int j = 0; j < nlon; ++j) {
      const double ph = 2 * kPi * j / nlon;
      V.emplace_back(radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph), radius * std::cos(th));
    }
  }
  V.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(V.size()) - 1;
  auto R = [&](int i, int j) { return 1 + (i - 1) * nlon + (j % nlon); };
  for (int j = 0; j < nlon; ++j) F.push_back({0, R(1, j), R(1, j + 1)});
  for (int i = 1; i < nlat; ++i)
    for (int j = 0; j < nlon; ++j) {
      F.push_back({R(i, j), R(i + 1, j), R(i + 1, j + 1)});
      F.push_back({R(i, j), R(i + 1, j + 1), R(i, j + 1)});
    }
  for (int j = 0; j < nlon; ++j) F.push_back({south, R(nlat, j + 1), R(nlat, j)});
  return fromLists(V, F);
}

TriangleMesh planeGrid(int m, double size, double jitter, uint64_t seed) {
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<int, 3>> F;
  const double h = size / m;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) {
      double x = i * h, y = j * h;
      if (i > 0 && j > 0 && i < m && j < m) {
        x += jitter * h * (2 * uniform01(seed) - 1);
        y += jitter * h * (2 * uniform01(seed) - 1);
      }
      V.emplace_back(x, y, 0);
    }
  auto I = [&](int i, int j) { return j * (m + 1) + i; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      if ((i + j) % 2 == 0) {
        F.push_back({I(i, j), I(i + 1, j), I(i + 1, j + 1)});
        F.push_back({I(i, j), I(i + 1, j + 1), I(i, j + 1)});
      } else {
        F.push_back({I(i, j), I(i + 1, j), I(i, j + 1)});
        F.push_back({I(i + 1, j), I(i + 1, j + 1), I(i, j + 1)});
      }
    }
  return fromLists(V, F);
}

namespace {
// Staggered rings: ring k has nphi vertices at angles 2 pi (j + 0.5 (k % 2)) / nphi.
std::vector<std::array<int, 3>> staggeredRingFaces(int nphi, int nrings) {
  std::vector<std::array<int, 3>> F;
  auto I = [&](int k, int j) { return k * nphi + ((j % nphi) + nphi) % nphi; };
  for (int k = 0; k + 1 < nrings; ++k)
    for (int j = 0; j < nphi; ++j) {
      if (k % 2 == 0) {
        F.push_back({I(k, j), I(k, j + 1), I(k + 1, j)});
        F.push_back({I(k, j + 1), I(k + 1, j + 1), I(k + 1, j)});
      } else {
        F.push_back({I(k, j), I(k + 1, j + 1), I(k + 1, j)});
        F.push_back({I(k, j), I(k, j + 1), I(k + 1, j + 1)});
      }
    }
  return F;
}
}  // namespace

TriangleMesh cylinder(int nphi, int nz, double radius, double height) {
  std::vector<Eigen::Vector3d> V;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j < nphi; ++j) {
      const double ph = 2 * kPi * (j + 0.5 * (k % 2)) / nphi;
      V.emplace_back(radius * std::cos(ph), radius * std::sin(ph), height * k / nz);
    }
  return fromLists(V, staggeredRingFaces(nphi, nz + 1));
}

TriangleMesh cone(int nphi, int nr, double halfAngle, double s0, double s1) {
  std::vector<Eigen::Vector3d> V;
  for (int k = 0; k <= nr; ++k) {
    const double s = s0 + (s1 - s0) * k / nr;
    for (int j = 0; j < nphi; ++j) {
      const double ph = 2 * kPi * (j + 0.5 * (k % 2)) / nphi;
      V.emplace_back(s * std::sin(halfAngle) * std::cos(ph), s * std::sin(halfAngle) * std::sin(ph),
                     s * std::cos(halfAngle));
    }
  }
  return fromLists(V, staggeredRingFaces(nphi, nr + 1));
}

TriangleMesh coffeeBean(int nlat, int nlon, double a, double b, double c, double depth, double width, int slots) {
  TriangleMesh m = uvSphere(nlat, nlon, 1.0);
  for (int i = 0; i < m.numVertices(); ++i) {
    // long axis x: map the unit sphere's z axis to x
    const Eigen::Vector3d u = m.V.row(i).transpose();
    double x = a * u.z(), y = b * u.y(), z = c * u.x();
    const double top = std::max(u.x(), 0.0);
    for (int s = 0; s < slots; ++s) {
      const double centre = slots == 1 ? 0.0 : (s == 0 ? -0.35 : 0.35);
      const double g = (u.y() - centre) / width;
      z -= depth * c * std::exp(-g * g) * top * top;
    }
    m.V.row(i) << x, y, z;
  }
  return m;
}

}  // namespace pssm::testing
