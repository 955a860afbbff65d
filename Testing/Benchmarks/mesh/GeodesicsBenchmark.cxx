// pssm-bench-geodesics: single-source MeshFIM (both local updates) side by side with Dijkstra on
// the edge graph and CGAL's exact method, near-field errors, the femur mesh, the geodesic table
// at d_max = 10 h, and point-to-point interpolation errors. Prints Markdown.
//
//   pssm-bench-geodesics [--quick] [--cgal-max N] [--sizes n1,n2,...] [--table-n n] [--sections a,b]
// Sizes are icosphere frequencies (10 n^2 + 2 vertices). Times are wall-clock, one thread for
// the single-source runs; the table is timed with 1 thread and with all threads.
#include <omp.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "CgalExact.h"
#include "GeodesicError.h"
#include "MeshShapes.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/Mesh/GeodesicTable.h"
#include "pssm/Mesh/MeshFIM.h"
#include "pssm/Mesh/MeshRepair.h"
#include "pssm/Mesh/SurfaceDistance.h"

using namespace pssm;
using pssm::testing::ErrorStats;
using pssm::testing::relativeError;

namespace {

constexpr double kPi = 3.14159265358979323846;

double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double threadCpu() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Median wall time of `runs` runs after a warm-up; `cpu` receives the median thread CPU time
// (what the single-threaded solve used of a core, less sensitive to a loaded machine).
double medianTime(int runs, const std::function<void()>& f, double* cpu = nullptr) {
  f();  // warm-up
  std::vector<double> t, c;
  for (int i = 0; i < runs; ++i) {
    const double c0 = threadCpu();
    t.push_back(seconds(f));
    c.push_back(threadCpu() - c0);
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  if (cpu) *cpu = c[c.size() / 2];
  return t[t.size() / 2];
}

std::string pct(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f%%", 100 * x);
  return b;
}
std::string ms(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", 1000 * s);
  return b;
}

void singleSource(const std::vector<int>& sizes, int cgalMax) {
  std::printf("\n### Single source, full mesh (unit icosphere, source at vertex 0, one thread)\n\n");
  std::printf("Error: mean relative error vs the great-circle distance over vertices beyond 2 h (cut locus > 0.95 pi "
              "excluded); vs exact: the same against CGAL's exact polyhedral distance.\n\n");
  std::printf("| vertices | setup | method | wall time | CPU time | Mvertices/s (CPU) | mean err (analytic) | max err | mean err (vs CGAL exact) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  omp_set_num_threads(1);
  for (int n : sizes) {
    const TriangleMesh m = testing::icosphere(n);
    const int nv = m.numVertices();
    const auto ref = testing::greatCircleDistances(m, m.V.row(0).transpose(), 1.0);
    MeshFIM* fimp = nullptr;
    const double setup = seconds([&] { fimp = new MeshFIM(m); });
    const MeshFIM& fim = *fimp;
    const double h = fim.meanEdgeLength();
    std::vector<double> exact;
    double tExact = 0, cExact = 0;
    if (nv <= cgalMax) {
      const double c0 = threadCpu();
      tExact = seconds([&] { exact = testing::cgalExactDistances(m, 0); });
      cExact = threadCpu() - c0;
    }
    auto row = [&](const char* name, double t, double cpu, const std::vector<double>& d, const char* setupText) {
      const ErrorStats e = relativeError(d, ref, 2 * h, 0.95 * kPi);
      std::string vsExact = exact.empty() ? "not run" : pct(relativeError(d, exact, 2 * h, 1e300).mean);
      std::printf("| %d | %s | %s | %s | %s | %.2f | %s | %s | %s |\n", nv, setupText, name, ms(t).c_str(),
                  ms(cpu).c_str(), nv / cpu / 1e6, pct(e.mean).c_str(), pct(e.max).c_str(), vsExact.c_str());
    };
    const std::string setupText = ms(setup);
    for (LocalUpdate u : {LocalUpdate::Planar, LocalUpdate::VirtualSource}) {
      FimOptions o;
      o.update = u;
      std::vector<double> d;
      double cpu = 0;
      const double t = medianTime(5, [&] { d = fim.solve(GeodesicSources::vertex(0), o); }, &cpu);
      row(u == LocalUpdate::Planar ? "MeshFIM planar" : "MeshFIM virtual source", t, cpu, d, setupText.c_str());
    }
    const MeshTopology topo(m);
    std::vector<double> dj;
    double cDij = 0;
    const double tDij = medianTime(3, [&] { dj = edgeGraphDistance(topo, {0}); }, &cDij);
    row("Dijkstra (edge graph)", tDij, cDij, dj, "-");
    if (!exact.empty()) row("CGAL exact (ICH)", tExact, cExact, exact, "-");
    else std::printf("| %d | - | CGAL exact (ICH) | not run (> %d vertices; time grows ~n^1.8) | | | | | |\n", nv, cgalMax);
    delete fimp;
    std::fflush(stdout);
  }
}

void nearField(int n, int nSources) {
  std::printf("\n### Near-field error (icosphere n=%d, %d vertices, %d sources; relative error vs great circle)\n\n", n,
              10 * n * n + 2, nSources);
  const TriangleMesh m = testing::icosphere(n);
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const double bins[] = {2, 4, 8, 16, 32};
  std::printf("| update | [2,4) h | [4,8) h | [8,16) h | [16,32) h | all beyond 2 h |\n|---|---|---|---|---|---|\n");
  for (LocalUpdate u : {LocalUpdate::Planar, LocalUpdate::VirtualSource}) {
    FimOptions o;
    o.update = u;
    std::vector<double> sum(5, 0.0);
    for (int s = 0; s < nSources; ++s) {
      const int src = (s * 7919 + 13) % m.numVertices();
      const auto ref = testing::greatCircleDistances(m, m.V.row(src).transpose(), 1.0);
      const auto d = fim.solve(GeodesicSources::vertex(src), o);
      for (int b = 0; b < 4; ++b) sum[b] += relativeError(d, ref, bins[b] * h, bins[b + 1] * h).mean;
      sum[4] += relativeError(d, ref, 2 * h, 0.95 * kPi).mean;
    }
    std::printf("| %s |", u == LocalUpdate::Planar ? "planar" : "virtual source");
    for (double v : sum) std::printf(" %s |", pct(v / nSources).c_str());
    std::printf("\n");
  }
  std::fflush(stdout);
}

void realMesh(const std::string& path, const char* name) {
  TriangleMesh m;
  try {
    m = repairMesh(readMesh(path));
  } catch (const std::exception& e) {
    std::printf("\n%s: not run (%s)\n", name, e.what());
    return;
  }
  omp_set_num_threads(1);
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const MeshTopology topo(m);
  std::printf("\n### %s (%d vertices, h = %.4g): error vs CGAL exact over vertices beyond 2 h\n\n", name,
              m.numVertices(), h);
  std::printf("| source vertex | CGAL time | planar | virtual source | Dijkstra | FIM planar time | FIM virtual time |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int src : {0, m.numVertices() / 3, (2 * m.numVertices()) / 3}) {
    std::vector<double> exact;
    const double tEx = seconds([&] { exact = testing::cgalExactDistances(m, src); });
    FimOptions planar;
    planar.update = LocalUpdate::Planar;
    std::vector<double> dp, dv;
    const double tp = medianTime(3, [&] { dp = fim.solve(GeodesicSources::vertex(src), planar); });
    const double tv = medianTime(3, [&] { dv = fim.solve(GeodesicSources::vertex(src)); });
    const auto dj = edgeGraphDistance(topo, {src});
    std::printf("| %d | %s | %s | %s | %s | %s | %s |\n", src, ms(tEx).c_str(),
                pct(relativeError(dp, exact, 2 * h, 1e300).mean).c_str(),
                pct(relativeError(dv, exact, 2 * h, 1e300).mean).c_str(),
                pct(relativeError(dj, exact, 2 * h, 1e300).mean).c_str(), ms(tp).c_str(), ms(tv).c_str());
    std::fflush(stdout);
  }
}

void table(int n, double dmaxInH) {
  const TriangleMesh m = testing::icosphere(n);
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const double dmax = dmaxInH * h;
  std::printf("\n### Geodesic table (icosphere n=%d, %d vertices, d_max = %.0f h)\n\n", n, m.numVertices(), dmaxInH);
  std::printf("| threads | build wall time | CPU time (all threads) | sources/s (wall) | stored pairs | pairs/vertex (lower triangle) | bytes/pair | total MB |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  const int hw = omp_get_num_procs();
  for (int threads : {1, hw}) {
    if (threads == hw && hw == 1) continue;
    omp_set_num_threads(threads);
    GeodesicTable t;
    const std::clock_t c0 = std::clock();
    const double time = seconds([&] { t = GeodesicTable::build(fim, dmax); });
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("| %d | %.2f s | %.2f s | %.0f | %zu | %.1f | %.3f | %.1f |\n", threads, time, cpu, m.numVertices() / time,
                t.numStoredPairs(), double(t.numStoredPairs()) / m.numVertices(), t.bytesPerPair(),
                t.memoryBytes() / 1e6);
    std::fflush(stdout);
  }
  omp_set_num_threads(hw);
}

void interpolation(int n, double dmaxInH, int nx, int perX) {
  const TriangleMesh m = testing::icosphere(n);
  const MeshFIM fim(m);
  const double h = fim.meanEdgeLength();
  const GeodesicTable t = GeodesicTable::build(fim, dmaxInH * h);
  FimOptions planar;
  planar.update = LocalUpdate::Planar;
  const GeodesicTable tp = GeodesicTable::build(fim, dmaxInH * h, planar);
  const SurfaceDistance sd(m, t), sdp(m, tp);
  uint64_t rng = 12345;
  const double edges[] = {0, 1, 2, 4, 6, 8};
  const int nb = 5;
  int missing = 0;
  std::vector<double> sum[4];
  for (auto& s : sum) s.assign(nb, 0.0);
  std::vector<int> count(nb, 0);
  auto randomPoint = [&](int f) {
    double a = testing::uniform01(rng), b = testing::uniform01(rng);
    if (a + b > 1) { a = 1 - a; b = 1 - b; }
    SurfacePoint p;
    p.face = f;
    p.bary = Eigen::Vector3d(1 - a - b, a, b);
    return p;
  };
  std::vector<Eigen::Vector3d> centroid(m.numFaces());
  for (int f = 0; f < m.numFaces(); ++f)
    centroid[f] = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
  for (int ix = 0; ix < nx; ++ix) {
    const int fx = static_cast<int>(testing::uniform01(rng) * m.numFaces());
    const SurfacePoint x = randomPoint(fx);
    const Eigen::Vector3d px = surfacePosition(m, x);
    std::vector<int> near;
    for (int f = 0; f < m.numFaces(); ++f)
      if ((centroid[f] - px).norm() < 8.5 * h) near.push_back(f);
    for (int k = 0; k < perX; ++k) {
      const SurfacePoint y = randomPoint(near[static_cast<size_t>(testing::uniform01(rng) * near.size())]);
      const Eigen::Vector3d py = surfacePosition(m, y);
      const double exact = std::atan2(px.normalized().cross(py.normalized()).norm(), px.normalized().dot(py.normalized()));
      const double r = exact / h;
      int b = 0;
      while (b < nb && !(r >= edges[b] && r < edges[b + 1])) ++b;
      if (b == nb || exact <= 0) continue;
      const double v[4] = {sd(x, y, PointDistanceScheme::TwoLayerBarycentric), sd(x, y, PointDistanceScheme::Trilateration),
                           sdp(x, y, PointDistanceScheme::TwoLayerBarycentric),
                           sdp(x, y, PointDistanceScheme::Trilateration)};
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]))) {
        ++missing;
        continue;
      }
      for (int s = 0; s < 4; ++s) sum[s][b] += std::abs(v[s] - exact) / exact;
      ++count[b];
    }
  }
  std::printf("\n### Point-to-point distance from the table (icosphere n=%d, d_max = %.0f h; mean relative error vs "
              "great circle, random point pairs)\n\n",
              n, dmaxInH);
  std::printf("| d / h | pairs | two-layer (virtual-source table) | trilateration (virtual-source table) | two-layer (planar "
              "table) | trilateration (planar table) |\n|---|---|---|---|---|---|\n");
  for (int b = 0; b < nb; ++b) {
    std::printf("| [%g,%g) | %d |", edges[b], edges[b + 1], count[b]);
    for (int s = 0; s < 4; ++s) std::printf(" %s |", pct(count[b] ? sum[s][b] / count[b] : 0).c_str());
    std::printf("\n");
  }
  std::printf("\n%d pairs below 8 h had a vertex pair beyond d_max (reported as far, not counted).\n", missing);
  std::fflush(stdout);
}

std::vector<int> parseList(const char* s) {
  std::vector<int> out;
  std::string t(s);
  size_t p = 0;
  while (p < t.size()) {
    size_t q = t.find(',', p);
    out.push_back(std::atoi(t.substr(p, q - p).c_str()));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {32, 64, 100, 316};
  int cgalMax = 45000, tableN = 100, nearN = 64;
  bool quick = false;
  std::string sections = "single,near,femur,table,interpolation";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--sections") && i + 1 < argc) sections = argv[++i];
    else if (!std::strcmp(argv[i], "--cgal-max") && i + 1 < argc) cgalMax = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) sizes = parseList(argv[++i]);
    else if (!std::strcmp(argv[i], "--table-n") && i + 1 < argc) tableN = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--quick] [--cgal-max N] [--sizes n1,n2] [--table-n n] [--sections "
                   "single,near,femur,table,interpolation]\n", argv[0]);
      return 2;
    }
  }
  if (quick) {
    sizes = {32, 64};
    cgalMax = 11000;
    tableN = 32;
    nearN = 32;
  }
  std::printf("## MeshFIM geodesics benchmark\n\n%d hardware threads reported by OpenMP.\n", omp_get_num_procs());
  auto want = [&](const char* s) { return ("," + sections + ",").find("," + std::string(s) + ",") != std::string::npos; };
  if (want("single")) singleSource(sizes, cgalMax);
  if (want("near")) nearField(nearN, 4);
  if (want("femur")) realMesh(std::string(PSSM_SHARED_DATA_DIR) + "/shapeworks/meshes/femur.ply", "femur.ply");
  if (want("table")) table(tableN, 10.0);
  if (want("interpolation")) interpolation(quick ? 32 : 64, 10.0, quick ? 100 : 400, 20);
  return 0;
}
