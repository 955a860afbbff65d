#include "pssm/Mesh/LocatedSurface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "pssm/Common/Exceptions.h"

namespace pssm {

void FaceFrame::baryGradients(Eigen::Vector3d g[3]) const {
  // l1 = row 0 of baryInverse . y, l2 = row 1, l0 = 1 - l1 - l2 (y in the face's 2D frame)
  const Eigen::Vector2d g1 = baryInverse.row(0).transpose(), g2 = baryInverse.row(1).transpose();
  g[1] = lift(g1);
  g[2] = lift(g2);
  g[0] = -(g[1] + g[2]);
}

FaceFrame faceFrameOf(const TriangleMesh& m, int f) {
  const Eigen::Vector3d p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0, nrm = e1.cross(e2);
  FaceFrame fr;
  fr.origin = p0;
  const double l1 = e1.norm();
  fr.u = l1 > 0 ? Eigen::Vector3d(e1 / l1) : Eigen::Vector3d::UnitX();
  fr.v = nrm.norm() > 0 ? Eigen::Vector3d(nrm.cross(e1).normalized()) : Eigen::Vector3d::UnitY();
  fr.q1 = Eigen::Vector2d(l1, 0);
  fr.q2 = Eigen::Vector2d(e2.dot(fr.u), e2.dot(fr.v));
  Eigen::Matrix2d S;
  S.row(0) = 2 * fr.q1.transpose();
  S.row(1) = 2 * fr.q2.transpose();
  Eigen::Matrix2d B;
  B.col(0) = fr.q1;
  B.col(1) = fr.q2;
  const double scale = e1.squaredNorm() + e2.squaredNorm();
  fr.wellConditioned = scale > 0 && std::abs(S.determinant()) > 1e-10 * scale && nrm.norm() > 1e-12 * scale;
  fr.sourceInverse = fr.wellConditioned ? Eigen::Matrix2d(S.inverse()) : Eigen::Matrix2d(Eigen::Matrix2d::Zero());
  fr.baryInverse = fr.wellConditioned ? Eigen::Matrix2d(B.inverse()) : Eigen::Matrix2d(Eigen::Matrix2d::Zero());
  return fr;
}

namespace {
int findRoot(std::vector<int>& parent, int v) {
  while (parent[std::size_t(v)] != v) {
    parent[std::size_t(v)] = parent[std::size_t(parent[std::size_t(v)])];
    v = parent[std::size_t(v)];
  }
  return v;
}
}  // namespace

LocatedSurface::LocatedSurface(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  if (mesh_.numFaces() == 0 || mesh_.numVertices() < 3)
    throw InvalidArgument("the surface mesh has no faces");
  tree_ = ClosestPointTree(mesh_);  // checks indices and finiteness
  const int nf = mesh_.numFaces(), nv = mesh_.numVertices();
  frames_.reserve(std::size_t(nf));
  double edgeSum = 0;
  std::vector<int> parent(static_cast<std::size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  for (int f = 0; f < nf; ++f) {
    frames_.push_back(faceFrameOf(mesh_, f));
    for (int k = 0; k < 3; ++k) {
      edgeSum += (mesh_.V.row(mesh_.F(f, k)) - mesh_.V.row(mesh_.F(f, (k + 1) % 3))).norm();
      const int a = findRoot(parent, mesh_.F(f, k)), b = findRoot(parent, mesh_.F(f, (k + 1) % 3));
      if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
    }
  }
  meanEdge_ = edgeSum / (3.0 * nf);
  // components: count faces per root, order by size (ties: the lowest face), label
  std::vector<int> rootFaces(std::size_t(nv), 0), firstFace(std::size_t(nv), -1);
  for (int f = 0; f < nf; ++f) {
    const int r = findRoot(parent, mesh_.F(f, 0));
    if (rootFaces[std::size_t(r)]++ == 0) firstFace[std::size_t(r)] = f;
  }
  std::vector<int> roots;
  for (int v = 0; v < nv; ++v)
    if (rootFaces[std::size_t(v)] > 0) roots.push_back(v);
  std::sort(roots.begin(), roots.end(), [&](int a, int b) {
    if (rootFaces[std::size_t(a)] != rootFaces[std::size_t(b)]) return rootFaces[std::size_t(a)] > rootFaces[std::size_t(b)];
    return firstFace[std::size_t(a)] < firstFace[std::size_t(b)];
  });
  std::vector<int> label(std::size_t(nv), -1);
  for (std::size_t c = 0; c < roots.size(); ++c) {
    label[std::size_t(roots[c])] = int(c);
    componentFaces_.push_back(rootFaces[std::size_t(roots[c])]);
  }
  numComponents_ = int(roots.size());
  faceComponent_.resize(std::size_t(nf));
  for (int f = 0; f < nf; ++f) faceComponent_[std::size_t(f)] = label[std::size_t(findRoot(parent, mesh_.F(f, 0)))];
  vertexComponent_.resize(std::size_t(nv));
  for (int v = 0; v < nv; ++v) vertexComponent_[std::size_t(v)] = label[std::size_t(findRoot(parent, v))];
}

int LocatedSurface::locate(const Eigen::Vector3d& x) const {
  if (!x.allFinite()) return -1;
  return tree_.closest(x).primitive;
}

int LocatedSurface::locate(const Eigen::Vector3d& x, int hint) const {
  if (hint >= 0 && hint < numFaces() && x.allFinite()) {
    const FaceFrame& f = frames_[std::size_t(hint)];
    if (f.wellConditioned) {
      const Eigen::Vector3d r = x - f.origin;
      const Eigen::Vector3d w = f.bary(Eigen::Vector2d(r.dot(f.u), r.dot(f.v)));
      const double off = std::abs(r.dot(f.normal()));
      if (w.minCoeff() >= -1e-9 && off <= 0.5 * meanEdge_) return hint;
    }
  }
  return locate(x);
}

int LocatedSurface::locateNear(const Eigen::Vector3d& x, int guess) const {
  if (!x.allFinite()) return -1;
  if (guess < 0 || guess >= numFaces()) return locate(x);
  const Eigen::Vector3d a = mesh_.V.row(mesh_.F(guess, 0)), b = mesh_.V.row(mesh_.F(guess, 1)),
                        c = mesh_.V.row(mesh_.F(guess, 2));
  const Eigen::Vector3d w = closestPointBarycentric(x, a, b, c);
  const double d = (w[0] * a + w[1] * b + w[2] * c - x).norm();
  // the tree's answer is the lexicographic minimum of (distance, face) over the faces within the
  // bound; the bound is at least the guess's distance, so it holds the global minimum
  const ClosestPointTree::Hit h = tree_.closest(x, d * (1 + 1e-9) + 1e-300);
  return h.primitive >= 0 ? h.primitive : locate(x);
}

SurfacePoint LocatedSurface::closestPoint(const Eigen::Vector3d& x, double* distance) const {
  SurfacePoint p;
  if (!x.allFinite()) {
    if (distance) *distance = std::numeric_limits<double>::infinity();
    return p;
  }
  const ClosestPointTree::Hit h = tree_.closest(x);
  p.face = h.primitive;
  p.bary = h.weights;
  if (distance) *distance = h.distance;
  return p;
}

Eigen::Vector3d LocatedSurface::barycentrics(int f, const Eigen::Vector3d& x) const {
  const FaceFrame& fr = frames_[std::size_t(f)];
  if (fr.wellConditioned) {
    const Eigen::Vector3d w = fr.bary(fr.coords(x));
    if (w.minCoeff() >= 0) return w;
  }
  const Eigen::Vector3d a = mesh_.V.row(mesh_.F(f, 0)), b = mesh_.V.row(mesh_.F(f, 1)), c = mesh_.V.row(mesh_.F(f, 2));
  return closestPointBarycentric(x, a, b, c);
}

}  // namespace pssm
