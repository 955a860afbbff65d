#include <gtest/gtest.h>

#include <cmath>

#include "MeshShapes.h"
#include "pssm/Mesh/MeshFIM.h"

namespace pssm {
namespace {

struct ErrorStats {
  double mean = 0, max = 0;
  int count = 0;
};

// Mean/max relative error over vertices with exact distance in (minD, maxD).
template <class Exact>
ErrorStats relativeError(const TriangleMesh& m, const std::vector<double>& d, Exact exact, double minD, double maxD) {
  ErrorStats s;
  double sum = 0;
  for (int i = 0; i < m.numVertices(); ++i) {
    const double e = exact(i);
    if (!(e > minD && e < maxD)) continue;
    const double r = std::abs(d[i] - e) / e;
    sum += r;
    s.max = std::max(s.max, r);
    ++s.count;
  }
  s.mean = s.count ? sum / s.count : 0;
  return s;
}

TEST(MeshFIM, SphereGreatCircle) {
  const TriangleMesh m = testing::icosphere(32, 2.0);
  MeshFIM fim(m);
  const int src = 0;
  const Eigen::Vector3d p = m.V.row(src).transpose().normalized();
  auto exact = [&](int i) { return 2.0 * std::acos(std::clamp(p.dot(m.V.row(i).transpose().normalized()), -1.0, 1.0)); };
  const double h = fim.meanEdgeLength();
  for (LocalUpdate u : {LocalUpdate::Planar, LocalUpdate::VirtualSource}) {
    FimOptions o;
    o.update = u;
    FimStatistics st;
    const auto d = fim.solve(GeodesicSources::vertex(src), o, &st);
    const auto e = relativeError(m, d, exact, 2 * h, 0.95 * M_PI * 2.0);
    std::printf("%s: mean %.4g%% max %.4g%% sweeps %d solves/vertex %.2f\n", u == LocalUpdate::Planar ? "planar" : "virtual",
                100 * e.mean, 100 * e.max, st.sweeps, double(st.vertexSolves) / m.numVertices());
    EXPECT_LT(e.mean, u == LocalUpdate::Planar ? 0.013 : 0.002);
  }
}

}  // namespace
}  // namespace pssm
