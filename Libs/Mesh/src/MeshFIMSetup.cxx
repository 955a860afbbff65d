// MeshFIM precompute: update triangles per vertex in intrinsic unfolded frames, with obtuse
// corners split into acute virtual triangles by unfolding the strip of faces beyond them.
#include <algorithm>
#include <cmath>
#include <string>

#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/MeshFIM.h"

namespace pssm {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxUnfoldDepth = 12;

struct P2 {
  double x, y;
};

double dist(P2 p, P2 q) { return std::hypot(p.x - q.x, p.y - q.y); }

// The point W with |W-P| = lp and |W-Q| = lq on the side of line PQ away from R.
P2 unfold(P2 P, P2 Q, double lp, double lq, P2 R) {
  const double c = dist(P, Q);
  const double ux = (Q.x - P.x) / c, uy = (Q.y - P.y) / c;
  const double along = (lp * lp - lq * lq + c * c) / (2 * c);
  const double h = std::sqrt(std::max(lp * lp - along * along, 0.0));
  // normal pointing away from R
  double nx = -uy, ny = ux;
  if ((R.x - P.x) * nx + (R.y - P.y) * ny > 0) { nx = -nx; ny = -ny; }
  return {P.x + along * ux + h * nx, P.y + along * uy + h * ny};
}

}  // namespace

MeshFIM::MeshFIM(const TriangleMesh& mesh, const Eigen::VectorXd* speed) : numVertices_(mesh.numVertices()) {
  const MeshTopology topo(mesh);
  meanEdge_ = topo.meanEdgeLength();
  std::vector<double> faceSlowness(topo.numFaces(), 1.0);
  if (speed) {
    if (speed->size() != numVertices_)
      throw InvalidArgument("MeshFIM: the speed has " + std::to_string(speed->size()) + " entries, the mesh " +
                            std::to_string(numVertices_) + " vertices");
    for (int i = 0; i < numVertices_; ++i)
      if (!std::isfinite((*speed)[i]) || (*speed)[i] <= 0)
        throw InvalidArgument("MeshFIM: the speed at vertex " + std::to_string(i) + " is " +
                              std::to_string((*speed)[i]) + "; speeds must be finite and > 0");
    for (int f = 0; f < topo.numFaces(); ++f) {
      const auto& t = topo.face(f);
      faceSlowness[f] = (1.0 / (*speed)[t[0]] + 1.0 / (*speed)[t[1]] + 1.0 / (*speed)[t[2]]) / 3.0;
    }
  }
  faces_.resize(topo.numFaces());
  faceSides_.resize(topo.numFaces());
  for (int f = 0; f < topo.numFaces(); ++f) {
    faces_[f] = topo.face(f);
    for (int k = 0; k < 3; ++k) faceSides_[f][k] = topo.sideLength(f, k) * faceSlowness[f];
  }
  buildUpdateTriangles(topo, faceSlowness);
}

void MeshFIM::buildUpdateTriangles(const MeshTopology& topo, const std::vector<double>& faceSlowness) {
  const int nf = topo.numFaces();
  // Collect (vertex, triangle) then bucket by vertex.
  std::vector<std::pair<int, UpdateTriangle>> all;
  all.reserve(static_cast<size_t>(nf) * 3 + nf / 2);
  auto emit = [&](int v, int A, int B, P2 pc, P2 pa, P2 pb, double slowness) {
    // frame A = (0,0), B = (c,0), C = (s0,-h)
    UpdateTriangle t;
    t.A = A;
    t.B = B;
    t.c = dist(pa, pb) * slowness;
    t.b = dist(pa, pc) * slowness;
    t.a = dist(pb, pc) * slowness;
    if (t.c > 0) {
      t.s0 = (t.b * t.b - t.a * t.a + t.c * t.c) / (2 * t.c);
      t.h = std::sqrt(std::max(t.b * t.b - t.s0 * t.s0, 0.0));
    } else {
      t.s0 = 0;
      t.h = t.b;
    }
    all.emplace_back(v, t);
  };

  for (int f = 0; f < nf; ++f) {
    const auto& tri = topo.face(f);
    for (int k = 0; k < 3; ++k) {
      const int C = tri[k], A = tri[(k + 1) % 3], B = tri[(k + 2) % 3];
      const double c = topo.sideLength(f, k);            // |AB|
      const double b = topo.sideLength(f, (k + 2) % 3);  // |CA| (opposite B)
      const double a = topo.sideLength(f, (k + 1) % 3);  // |CB| (opposite A)
      // frame: C at origin, A on +x, B in the upper half plane
      const double cosC = (a > 0 && b > 0) ? std::clamp((a * a + b * b - c * c) / (2 * a * b), -1.0, 1.0) : 1.0;
      const double angC = std::acos(cosC);
      const P2 pc{0, 0}, pa{b, 0}, pb{a * cosC, a * std::sqrt(std::max(1 - cosC * cosC, 0.0))};
      if (angC <= kPi / 2 + 1e-12) {
        emit(C, A, B, pc, pa, pb, faceSlowness[f]);
        continue;
      }
      ++setup_.obtuseCorners;
      // Walk the strip of faces beyond AB until a vertex lies in the acute section
      // [angC - 90deg, 90deg] measured from CA towards CB.
      const double lo = angC - kPi / 2, hi = kPi / 2;
      int p = A, q = B, g = topo.oppositeFace(f, k);
      P2 pp = pa, pq = pb, prev = pc;
      bool done = false;
      for (int depth = 0; depth < kMaxUnfoldDepth && g >= 0; ++depth) {
        const int cp = topo.cornerOf(g, p), cq = topo.cornerOf(g, q);
        const int cw = 3 - cp - cq;
        const int w = topo.face(g)[cw];
        const double lpw = topo.sideLength(g, cq), lqw = topo.sideLength(g, cp);
        const P2 pw = unfold(pp, pq, lpw, lqw, prev);
        const double th = std::atan2(pw.y, pw.x);
        if (th >= lo && th <= hi) {
          emit(C, A, w, pc, pa, pw, faceSlowness[f]);
          emit(C, w, B, pc, pw, pb, faceSlowness[f]);
          ++setup_.splitCorners;
          done = true;
          break;
        }
        if (th < lo) {  // the section lies between W and Q: cross edge (w, q), opposite p
          g = topo.oppositeFace(g, cp);
          prev = pp;
          p = w;
          pp = pw;
        } else {  // between P and W: cross edge (p, w), opposite q
          g = topo.oppositeFace(g, cq);
          prev = pq;
          q = w;
          pq = pw;
        }
      }
      if (!done) {
        ++setup_.unsplitCorners;
        emit(C, A, B, pc, pa, pb, faceSlowness[f]);
      }
    }
  }

  // Bucket by vertex (stable: keeps face order), then dependents.
  triStart_.assign(numVertices_ + 1, 0);
  for (const auto& [v, t] : all) ++triStart_[v + 1];
  for (int i = 0; i < numVertices_; ++i) triStart_[i + 1] += triStart_[i];
  tris_.resize(all.size());
  {
    std::vector<int> fill(triStart_.begin(), triStart_.end() - 1);
    for (const auto& [v, t] : all) tris_[fill[v]++] = t;
  }
  setup_.updateTrianglesPerVertex = numVertices_ ? static_cast<double>(tris_.size()) / numVertices_ : 0.0;

  // Dependents: counting sort by upwind vertex, then sort + unique within each bucket.
  std::vector<int> count(numVertices_ + 1, 0), raw(tris_.size() * 2);
  for (const auto& t : tris_) { ++count[t.A + 1]; ++count[t.B + 1]; }
  for (int i = 0; i < numVertices_; ++i) count[i + 1] += count[i];
  {
    std::vector<int> fill(count.begin(), count.end() - 1);
    for (int v = 0; v < numVertices_; ++v)
      for (int i = triStart_[v]; i < triStart_[v + 1]; ++i) {
        raw[fill[tris_[i].A]++] = v;
        raw[fill[tris_[i].B]++] = v;
      }
  }
  depStart_.assign(numVertices_ + 1, 0);
  depIndex_.clear();
  depIndex_.reserve(raw.size() / 2 + 16);
  for (int u = 0; u < numVertices_; ++u) {
    auto b = raw.begin() + count[u], e = raw.begin() + count[u + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    depIndex_.insert(depIndex_.end(), b, e);
    depStart_[u + 1] = static_cast<int>(depIndex_.size());
  }
}

}  // namespace pssm
