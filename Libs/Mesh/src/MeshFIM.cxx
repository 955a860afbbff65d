// MeshFIM solve: the active-list iteration (Gauss-Seidel sweeps over a FIFO list with in-list
// flags, epsilon convergence, neighbour activation, sparse reset of touched vertices).
#include "pssm/Mesh/MeshFIM.h"

#include <cmath>
#include <queue>
#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
enum : uint8_t { kIdle = 0, kActive = 1 };
}  // namespace

inline double MeshFIM::update(int v, const Workspace& ws, bool circular, int& labelOut) const {
  const double* T = ws.T.data();
  const int* label = ws.label.data();
  double best = T[v];
  int lab = labelOut;
  for (int i = triStart_[v], e = triStart_[v + 1]; i < e; ++i) {
    const UpdateTriangle& t = tris_[i];
    const double tA = T[t.A], tB = T[t.B];
    // edge (Dijkstra-like) candidates through a vertex
    if (tA + t.b < best) { best = tA + t.b; lab = label[t.A]; }
    if (tB + t.a < best) { best = tB + t.a; lab = label[t.B]; }
    if (!(tA < kInf && tB < kInf) || !(t.c > 0)) continue;
    const int lA = label[t.A], lB = label[t.B];
    if (circular && lA >= 0 && lA == lB) {
      // virtual source S = (x, y), y >= 0, with |S - A| = tA, |S - B| = tB
      const double x = ((tA - tB) * (tA + tB) + t.c * t.c) / (2 * t.c);
      const double y2 = (tA - x) * (tA + x);
      if (y2 >= -1e-12 * tA * tA) {
        const double y = std::sqrt(std::max(y2, 0.0));
        const double denom = y + t.h;
        const double xc = denom > 0 ? x + (y / denom) * (t.s0 - x) : x;
        const double slack = 1e-9 * t.c;
        if (xc >= -slack && xc <= t.c + slack) {
          const double dx = t.s0 - x, dy = t.h + y;
          const double val = std::sqrt(dx * dx + dy * dy);
          if (val < best) { best = val; lab = lA; }
          continue;
        }
      }
      // no virtual source seen through this edge: planar below
    }
    // planar (Hopf-Lax): minimise tA + (x/c) delta + |(x, 0) - (s0, -h)| over x in [0, c]
    const double delta = tB - tA;
    const double kappa = -delta / t.c;
    if (kappa * kappa >= 1.0) continue;  // characteristic outside: edge candidates only
    const double r = 1.0 / std::sqrt(1.0 - kappa * kappa);
    const double xs = t.s0 + kappa * t.h * r;
    if (xs <= 0.0 || xs >= t.c) continue;  // clamped: an edge candidate
    const double val = tA + xs * delta / t.c + t.h * r;
    if (val < best) { best = val; lab = lA == lB ? lA : -1; }
  }
  labelOut = lab;
  return best;
}

void MeshFIM::reset(Workspace& ws) const {
  for (int v : ws.touched) {
    ws.T[v] = kInf;
    ws.label[v] = -1;
    ws.state[v] = kIdle;
  }
  ws.touched.clear();
  ws.active.clear();
  ws.next.clear();
}

void MeshFIM::run(const GeodesicSources& sources, const FimOptions& options, Workspace& ws,
                  FimStatistics* stats) const {
  if (static_cast<int>(ws.T.size()) != numVertices_) {
    ws.T.assign(numVertices_, kInf);
    ws.label.assign(numVertices_, -1);
    ws.state.assign(numVertices_, kIdle);
    ws.touched.clear();
  }
  if (sources.vertices.empty() && sources.points.empty() && sources.vertexValues.empty())
    throw InvalidArgument("MeshFIM: no source vertices or points given");
  if (!(options.tolerance > 0) || !(options.stopDistance > 0))
    throw InvalidArgument("MeshFIM: the tolerance and the stop distance must be > 0");
  const double eps = options.tolerance * (meanEdge_ > 0 ? meanEdge_ : 1.0);
  const bool circular = options.update == LocalUpdate::VirtualSource;
  const double nearField = 10.0 * meanEdge_;  // full re-solves around point sources
  double* T = ws.T.data();
  int* label = ws.label.data();
  uint8_t* state = ws.state.data();
  auto setValue = [&](int v, double d, int lab) {
    if (T[v] == kInf) ws.touched.push_back(v);
    T[v] = d;
    label[v] = lab;
  };

  // Seeds: distance 0 at vertices; exact in-face distances at the corners of source faces.
  int id = 0;
  for (int v : sources.vertices) {
    if (v < 0 || v >= numVertices_) {
      reset(ws);
      throw InvalidArgument("MeshFIM: source vertex " + std::to_string(v) + " is out of range (the mesh has " +
                            std::to_string(numVertices_) + " vertices)");
    }
    if (T[v] > 0.0) setValue(v, 0.0, sources.pointSources ? id : -1);
    ++id;
  }
  for (const auto& p : sources.points) {
    const auto& w = p.bary;
    if (p.face < 0 || p.face >= static_cast<int>(faces_.size()) || !w.allFinite() || w.minCoeff() < -1e-9 ||
        std::abs(w.sum() - 1.0) > 1e-6) {
      reset(ws);
      throw InvalidArgument("MeshFIM: source point " + std::to_string(id - static_cast<int>(sources.vertices.size())) +
                            " (face " + std::to_string(p.face) +
                            ") is not a valid surface point (face in range, barycentrics >= 0 summing to 1)");
    }
    const auto& side = faceSides_[p.face];  // side k is opposite corner k
    // |P - V_k|^2 = sum_i w_i |V_i - V_k|^2 - sum_{i<j} w_i w_j |V_i - V_j|^2 (intrinsic)
    const double l01 = side[2], l12 = side[0], l02 = side[1];
    const double cross = w[0] * w[1] * l01 * l01 + w[1] * w[2] * l12 * l12 + w[0] * w[2] * l02 * l02;
    const double d2[3] = {w[1] * l01 * l01 + w[2] * l02 * l02 - cross, w[0] * l01 * l01 + w[2] * l12 * l12 - cross,
                          w[0] * l02 * l02 + w[1] * l12 * l12 - cross};
    for (int k = 0; k < 3; ++k) {
      const int v = faces_[p.face][k];
      const double d = std::sqrt(std::max(d2[k], 0.0));
      if (d < T[v]) setValue(v, d, sources.pointSources ? id : -1);
    }
    ++id;
  }

  for (const auto& [v, d] : sources.vertexValues) {
    if (v < 0 || v >= numVertices_ || !(d >= 0) || !std::isfinite(d)) {
      reset(ws);
      throw InvalidArgument("MeshFIM: initial value " + std::to_string(d) + " at vertex " + std::to_string(v) +
                            " is invalid (vertex out of range or value not finite and >= 0)");
    }
    if (d < T[v]) setValue(v, d, sources.pointSources ? id : -1);
    ++id;
  }

  long long solves = 0;
  auto tryActivate = [&](int n) {
    if (state[n] != kIdle) return;
    int lab = label[n];
    const double q = update(n, ws, circular, lab);
    ++solves;
    const double old = T[n];
    if (q < old) {
      setValue(n, q, lab);
      if (old - q > eps) {
        state[n] = kActive;
        ws.next.push_back(n);
      }
    }
  };
  ws.next.clear();
  const size_t nSeeds = ws.touched.size();
  for (size_t i = 0; i < nSeeds; ++i) {
    const int s = ws.touched[i];
    for (int j = depStart_[s]; j < depStart_[s + 1]; ++j) tryActivate(depIndex_[j]);
  }
  int sweeps = 0;
  bool converged = true;
  while (!ws.next.empty()) {
    if (sweeps >= options.maxSweeps) { converged = false; break; }
    ++sweeps;
    ws.active.swap(ws.next);
    ws.next.clear();
    for (int v : ws.active) {
      const double p = T[v];
      int lab = label[v];
      const double q = update(v, ws, circular, lab);
      ++solves;
      if (q < p) { T[v] = q; label[v] = lab; }
      if (p - q <= eps) {  // converged: wake the vertices that read v
        state[v] = kIdle;
        if (T[v] <= options.stopDistance) {
          // Planar updates on acute (virtual) triangles are causal: a dependent already below v is
          // upwind of it and v cannot lower it, so it is not re-solved (halves the solves). The
          // circular update is not causal: within 10 h of a point source, where the virtual sources
          // of neighbouring vertices still disagree, every dependent is woken; beyond, the fronts
          // are consistent and the same skip applies (measured: no change in the errors).
          const double tv = (circular && label[v] >= 0 && T[v] < nearField) ? -kInf : T[v];
          for (int j = depStart_[v]; j < depStart_[v + 1]; ++j)
            if (T[depIndex_[j]] > tv) tryActivate(depIndex_[j]);
        }
      } else {
        ws.next.push_back(v);
      }
    }
  }
  for (int v : ws.next) state[v] = kIdle;
  ws.next.clear();
  ws.active.clear();
  if (stats) {
    stats->sweeps = sweeps;
    stats->vertexSolves = solves;
    stats->touchedVertices = static_cast<int>(ws.touched.size());
    stats->converged = converged;
  }
}

std::vector<double> MeshFIM::solve(const GeodesicSources& sources, const FimOptions& options,
                                   FimStatistics* stats) const {
  Workspace ws;
  run(sources, options, ws, stats);
  return std::move(ws.T);
}

std::vector<std::vector<double>> MeshFIM::solveBatch(const std::vector<GeodesicSources>& sources,
                                                     const FimOptions& options,
                                                     std::vector<FimStatistics>* stats) const {
  std::vector<std::vector<double>> out(sources.size());
  if (stats) stats->assign(sources.size(), FimStatistics{});
  const long n = static_cast<long>(sources.size());
  std::string firstError;
  bool failed = false;
#pragma omp parallel
  {
    Workspace ws;
#pragma omp for schedule(dynamic, 1)
    for (long i = 0; i < n; ++i) {
      try {
        run(sources[i], options, ws, stats ? &(*stats)[std::size_t(i)] : nullptr);
        out[i] = ws.T;
        reset(ws);
      } catch (const std::exception& e) {
#pragma omp critical(pssm_fim_batch_error)
        if (!failed || firstError.empty()) {
          failed = true;
          firstError = "source set " + std::to_string(i) + ": " + e.what();
        }
      }
    }
  }
  if (failed) throw InvalidArgument(firstError);
  return out;
}

std::vector<double> edgeGraphDistance(const MeshTopology& topo, const std::vector<int>& sources) {
  const int n = topo.numVertices();
  std::vector<double> d(n, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int s : sources) {
    if (s < 0 || s >= n)
      throw InvalidArgument("edge-graph distance: source vertex " + std::to_string(s) + " is out of range");
    d[s] = 0;
    heap.emplace(0.0, s);
  }
  // edge lengths by neighbour: walk each vertex's faces would be slower; use a per-vertex map
  // through the one-ring order (neighbours sorted) built from the edge list once.
  std::vector<int> start(n + 1, 0);
  for (int e = 0; e < topo.numEdges(); ++e) {
    ++start[topo.edgeVertices(e)[0] + 1];
    ++start[topo.edgeVertices(e)[1] + 1];
  }
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::pair<int, double>> adj(start[n]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int e = 0; e < topo.numEdges(); ++e) {
    const auto& ev = topo.edgeVertices(e);
    adj[fill[ev[0]]++] = {ev[1], topo.edgeLength(e)};
    adj[fill[ev[1]]++] = {ev[0], topo.edgeLength(e)};
  }
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[v]) continue;
    for (int i = start[v]; i < start[v + 1]; ++i) {
      const double nd = dv + adj[i].second;
      if (nd < d[adj[i].first]) {
        d[adj[i].first] = nd;
        heap.emplace(nd, adj[i].first);
      }
    }
  }
  return d;
}

}  // namespace pssm
