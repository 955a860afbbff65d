// Speed of the per-particle operations the optimizer calls (Google Benchmark; not a test).
#include <benchmark/benchmark.h>

#include "TestShapes.h"
#include "pssm/Particles/ParticleSystem.h"

using namespace pssm;
using namespace pssm::test;

namespace {

const ImplicitSurfaceDomain<3>& sphere40() {
  static const auto dom = sphereDomain<3>(PointD<3>::Zero(), 40, 100, 1.0);
  return *dom;
}

/// Spline evaluation at points near the r = 40 sphere; range(0) = 1 adds the Hessian.
void BM_Evaluate(benchmark::State& state) {
  const auto& dom = sphere40();
  const bool withHessian = state.range(0) != 0;
  std::mt19937_64 rng(1);
  std::vector<PointD<3>> pts;
  for (int i = 0; i < 1024; ++i) pts.push_back(40 * randomUnit<3>(rng));
  std::size_t k = 0;
  double v;
  PointD<3> g;
  MatrixD<3> h;
  for (auto _ : state) {
    dom.evaluate(pts[k++ % pts.size()], &v, &g, withHessian ? &h : nullptr);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_Evaluate)->Arg(0)->Arg(1);

void BM_MoveTangentStep(benchmark::State& state) {
  const auto& dom = sphere40();
  std::mt19937_64 rng(3);
  std::vector<PointD<3>> pts, steps;
  for (int i = 0; i < 1024; ++i) {
    pts.push_back(dom.project(40 * randomUnit<3>(rng)));
    steps.push_back(dom.projectToTangent(pts.back(), randomUnit<3>(rng)));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t j = k++ % pts.size();
    benchmark::DoNotOptimize(dom.move(pts[j], steps[j]));
  }
}
BENCHMARK(BM_MoveTangentStep);

/// Neighbour query on n particles spread over the r = 40 sphere, radius = 3 x mean spacing.
void BM_Neighbors(benchmark::State& state) {
  const int n = int(state.range(0));
  const bool adapt = state.range(1) != 0;
  std::mt19937_64 rng(4);
  PositionsD<3> P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) = (40 * randomUnit<3>(rng)).transpose();
  HashGrid<3> grid(3.0);  // the system's default cell: 3 x spacing
  grid.rebuild(P);
  const double radius = 3 * std::sqrt(4 * M_PI * 1600 / n);
  std::vector<Neighbor> out;
  int i = 0;
  for (auto _ : state) {
    if (adapt)
      grid.queryAdapting(grid.point(i), radius, i, out);
    else
      grid.query(grid.point(i), radius, i, out);
    i = (i + 1) % n;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["neighbours"] = double(out.size());
}
BENCHMARK(BM_Neighbors)->ArgsProduct({{128, 256, 512, 1024, 4096}, {0, 1}});

}  // namespace

BENCHMARK_MAIN();
