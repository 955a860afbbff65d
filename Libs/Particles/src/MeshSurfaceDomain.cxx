#include "pssm/Particles/MeshSurfaceDomain.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <sstream>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/IO/MeshIO.h"
#include "pssm/Mesh/ClosestPointTree.h"
#include "pssm/Mesh/MeshRepair.h"
#include "pssm/Mesh/MeshTopology.h"

namespace pssm {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// "mesh: ..." messages of the Mesh component, renamed after the subject.
std::string renamed(const std::string& subject, const std::string& what) {
  const std::string prefix = "mesh: ";
  return subject + ": " + (what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
}

/// The mesh with only the faces marked in `keep` and the vertices they use (order kept).
TriangleMesh subMesh(const TriangleMesh& m, const std::vector<char>& keep) {
  std::vector<int> index(std::size_t(m.numVertices()), -1);
  int nf = 0;
  for (int f = 0; f < m.numFaces(); ++f)
    if (keep[std::size_t(f)]) {
      ++nf;
      for (int k = 0; k < 3; ++k) index[std::size_t(m.F(f, k))] = 0;
    }
  int nv = 0;
  for (auto& i : index)
    if (i == 0) i = nv++;
  TriangleMesh out;
  out.V.resize(nv, 3);
  for (int v = 0; v < m.numVertices(); ++v)
    if (index[std::size_t(v)] >= 0) out.V.row(index[std::size_t(v)]) = m.V.row(v);
  out.F.resize(nf, 3);
  for (int f = 0, j = 0; f < m.numFaces(); ++f)
    if (keep[std::size_t(f)]) {
      for (int k = 0; k < 3; ++k) out.F(j, k) = index[std::size_t(m.F(f, k))];
      ++j;
    }
  return out;
}

double faceAreaOf(const TriangleMesh& m, int f) {
  const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

/// Connected components through shared edges, labelled in the order of their lowest face.
std::vector<int> edgeComponents(const MeshTopology& topo, int& count) {
  std::vector<int> label(std::size_t(topo.numFaces()), -1);
  count = 0;
  std::vector<int> stack;
  for (int s = 0; s < topo.numFaces(); ++s) {
    if (label[std::size_t(s)] >= 0) continue;
    label[std::size_t(s)] = count;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int g = topo.oppositeFace(f, k);
        if (g >= 0 && label[std::size_t(g)] < 0) {
          label[std::size_t(g)] = count;
          stack.push_back(g);
        }
      }
    }
    ++count;
  }
  return label;
}

/// Does face f traverse the directed edge a -> b?
bool traverses(const TriangleMesh& m, int f, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (m.F(f, k) == a && m.F(f, (k + 1) % 3) == b) return true;
  return false;
}

/// Consistent orientation (breadth first from face 0; one connected component), keeping the
/// orientation most faces already had; outward (positive signed volume) when the mesh is closed.
/// Returns the number of faces flipped.
int orient(TriangleMesh& m, const std::string& subject) {
  const MeshTopology topo(m);
  std::vector<int> flip(std::size_t(m.numFaces()), -1);
  std::deque<int> queue{0};
  flip[0] = 0;
  while (!queue.empty()) {
    const int f = queue.front();
    queue.pop_front();
    for (int k = 0; k < 3; ++k) {
      const int g = topo.oppositeFace(f, k);
      if (g < 0) continue;
      // Edge opposite corner k of f as f (as stored) traverses it.
      const int a = m.F(f, (k + 1) % 3), b = m.F(f, (k + 2) % 3);
      // Consistent neighbours traverse it the other way; a same-direction neighbour is flipped
      // relative to f.
      const int want = flip[std::size_t(f)] ^ int(traverses(m, g, a, b));
      if (flip[std::size_t(g)] < 0) {
        flip[std::size_t(g)] = want;
        queue.push_back(g);
      } else if (flip[std::size_t(g)] != want) {
        throw InvalidArgument(subject + ": the mesh is not orientable (faces " + std::to_string(f) + " and " +
                              std::to_string(g) + " cannot agree on a side); mesh domains need an orientable surface");
      }
    }
  }
  int flipped = 0;
  for (int x : flip) flipped += x == 1;
  if (2 * flipped > m.numFaces()) {  // keep the majority's orientation
    for (int& x : flip) x ^= 1;
    flipped = m.numFaces() - flipped;
  }
  bool closed = true;
  for (int e = 0; e < topo.numEdges() && closed; ++e) closed = !topo.isBoundaryEdge(e);
  if (closed) {
    double volume = 0;
    for (int f = 0; f < m.numFaces(); ++f) {
      Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      if (flip[std::size_t(f)]) std::swap(b, c);
      volume += a.dot(b.cross(c));
    }
    if (volume < 0) {
      for (int& x : flip) x ^= 1;
      flipped = m.numFaces() - flipped;
    }
  }
  for (int f = 0; f < m.numFaces(); ++f)
    if (flip[std::size_t(f)]) std::swap(m.F(f, 1), m.F(f, 2));
  return flipped;
}

/// The cleaning of the header's rules.
TriangleMesh clean(const TriangleMesh& in, const MeshDomainOptions& opt, const std::string& subject,
                   MeshDomainRepair& rep) {
  if (in.numFaces() == 0) throw InvalidArgument(subject + ": the mesh has no triangles");
  for (int v = 0; v < in.numVertices(); ++v)
    if (!in.V.row(v).allFinite())
      throw InvalidArgument(subject + ": vertex " + std::to_string(v) +
                            " has a non-finite coordinate; mesh domains need finite vertices");
  MeshRepairOptions ro;
  ro.removeUnreferencedVertices = true;
  MeshRepairReport rr;
  TriangleMesh m;
  try {
    m = repairMesh(in, ro, &rr);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(renamed(subject, e.what()) + " (mesh domains need every edge on at most two faces)");
  }
  rep.mergedVertices = rr.mergedVertices;
  rep.removedDegenerateFaces = rr.removedDegenerateFaces;
  rep.removedDuplicateFaces = rr.removedDuplicateFaces;
  rep.removedUnreferencedVertices = rr.removedUnreferencedVertices;
  if (m.numFaces() == 0)
    throw InvalidArgument(subject + ": no triangle is left after removing " + std::to_string(rr.removedDegenerateFaces) +
                          " degenerate (zero-area) faces");
  std::ostringstream warn;
  if (rr.changed()) warn << rr.summary();
  {
    const MeshTopology topo(m);
    int count = 0;
    const std::vector<int> label = edgeComponents(topo, count);
    rep.components = count;
    if (count > 1) {
      std::vector<double> area(std::size_t(count), 0.0);
      for (int f = 0; f < m.numFaces(); ++f) area[std::size_t(label[std::size_t(f)])] += faceAreaOf(m, f);
      int best = 0;
      for (int c = 1; c < count; ++c)
        if (area[std::size_t(c)] > area[std::size_t(best)]) best = c;
      if (!opt.keepLargestComponent)
        throw InvalidArgument(subject + ": the mesh has " + std::to_string(count) +
                              " connected components; a mesh domain is one connected surface");
      std::vector<char> keep(std::size_t(m.numFaces()));
      for (int f = 0; f < m.numFaces(); ++f) keep[std::size_t(f)] = label[std::size_t(f)] == best;
      const int before = m.numFaces();
      m = subMesh(m, keep);
      rep.removedComponentFaces = before - m.numFaces();
      if (warn.tellp() > 0) warn << "; ";
      warn << count << " connected components: kept the largest (" << m.numFaces() << " faces, area "
           << area[std::size_t(best)] << "), dropped " << rep.removedComponentFaces << " faces";
    }
  }
  rep.flippedFaces = orient(m, subject);
  if (rep.flippedFaces > 0) {
    if (warn.tellp() > 0) warn << "; ";
    warn << "re-oriented " << rep.flippedFaces << " faces";
  }
  if (warn.tellp() > 0) log::warning(subject + ": mesh repaired for the mesh domain: " + warn.str());
  return m;
}

void clampBary(Vec3& b) {
  b = b.cwiseMax(0.0);
  const double s = b.sum();
  b = s > 0 ? Vec3(b / s) : Vec3::Constant(1.0 / 3);
}

/// Orthonormal tangent basis of the plane with unit normal n.
Eigen::Matrix<double, 3, 2> tangentBasis(const Vec3& n) {
  const Vec3 helper = std::abs(n(0)) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t1 = n.cross(helper).normalized();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = t1;
  B.col(1) = n.cross(t1);
  return B;
}

constexpr int kMaxCrossings = 100000;
constexpr int kMaxStationaryCrossings = 64;  // crossings in a row that make no progress (round a vertex)

}  // namespace

struct MeshSurfaceDomain::Impl {
  std::string subject;
  MeshDomainOptions options;
  MeshDomainRepair repair;
  TriangleMesh mesh;
  std::optional<MeshTopology> topo;
  std::vector<Vec3> faceNormal;
  std::vector<double> faceArea;
  std::vector<std::array<Vec3, 3>> baryGradient;  // grad of each barycentric coordinate (face plane)
  std::vector<Vec3> vertexNormal;
  std::vector<Mat3> vertexShape;  // curvature tensors (world frame, tangential)
  std::vector<char> faceOnBoundary;
  std::vector<std::array<int, 2>> boundaryEdges;
  ClosestPointTree faces, boundary;
  Vec3 lo, hi, growLo, growHi;
  double meanEdge = 1;

  Vec3 vertex(int v) const { return mesh.V.row(v).transpose(); }
  Vec3 interpolatedNormalRaw(const Location& l) const {
    Vec3 m = Vec3::Zero();
    for (int k = 0; k < 3; ++k) m += l.bary[k] * vertexNormal[std::size_t(mesh.F(l.face, k))];
    return m;
  }
  /// Sum_i n_i grad(b_i)^T: the derivative of the unnormalized interpolated normal in face f.
  Mat3 rawNormalDerivative(int f) const {
    Mat3 J = Mat3::Zero();
    for (int k = 0; k < 3; ++k) J += vertexNormal[std::size_t(mesh.F(f, k))] * baryGradient[std::size_t(f)][std::size_t(k)].transpose();
    return J;
  }
  void build(const TriangleMesh& in);
};

void MeshSurfaceDomain::Impl::build(const TriangleMesh& in) {
  if (!(options.boundaryInset >= 0 && options.boundaryInset < 0.5) || options.curvatureSmoothingRings < 0)
    throw InvalidArgument(subject + ": mesh domain options: boundary inset must be in [0, 0.5), smoothing rings >= 0");
  mesh = clean(in, options, subject, repair);
  topo.emplace(mesh);
  const int nf = mesh.numFaces(), nv = mesh.numVertices();
  meanEdge = topo->meanEdgeLength();
  faceNormal.resize(std::size_t(nf));
  faceArea.resize(std::size_t(nf));
  baryGradient.resize(std::size_t(nf));
  vertexNormal.assign(std::size_t(nv), Vec3::Zero());
  for (int f = 0; f < nf; ++f) {
    const Vec3 a[3] = {vertex(mesh.F(f, 0)), vertex(mesh.F(f, 1)), vertex(mesh.F(f, 2))};
    const Vec3 c = (a[1] - a[0]).cross(a[2] - a[0]);
    const double twiceArea = c.norm();
    const Vec3 n = c / twiceArea;
    faceNormal[std::size_t(f)] = n;
    faceArea[std::size_t(f)] = 0.5 * twiceArea;
    for (int k = 0; k < 3; ++k) {
      baryGradient[std::size_t(f)][std::size_t(k)] = n.cross(a[(k + 2) % 3] - a[(k + 1) % 3]) / twiceArea;
      vertexNormal[std::size_t(mesh.F(f, k))] += topo->cornerAngle(f, k) * n;  // angle-weighted
    }
  }
  for (int v = 0; v < nv; ++v) {
    Vec3& n = vertexNormal[std::size_t(v)];
    const double len = n.norm();
    n = len > 1e-300 ? Vec3(n / len) : faceNormal[std::size_t(*topo->facesBegin(v))];
  }
  // Curvature tensors: per face the symmetric tangential part of d n / d x at the centroid,
  // area-weighted onto the vertices, then one-ring averages.
  std::vector<Mat3> acc(std::size_t(nv), Mat3::Zero());
  std::vector<double> wsum(std::size_t(nv), 0.0);
  for (int f = 0; f < nf; ++f) {
    Vec3 m = Vec3::Zero();
    for (int k = 0; k < 3; ++k) m += vertexNormal[std::size_t(mesh.F(f, k))] / 3.0;
    const double len = m.norm();
    if (!(len > 1e-12)) continue;
    const Vec3 nc = m / len;
    const Mat3 J = (Mat3::Identity() - nc * nc.transpose()) * rawNormalDerivative(f) / len;
    const Vec3 nf_ = faceNormal[std::size_t(f)];
    const Mat3 P = Mat3::Identity() - nf_ * nf_.transpose();
    Mat3 S = P * J * P;
    S = 0.5 * (S + S.transpose()).eval();
    for (int k = 0; k < 3; ++k) {
      acc[std::size_t(mesh.F(f, k))] += faceArea[std::size_t(f)] * S;
      wsum[std::size_t(mesh.F(f, k))] += faceArea[std::size_t(f)];
    }
  }
  vertexShape.resize(std::size_t(nv));
  for (int v = 0; v < nv; ++v)
    vertexShape[std::size_t(v)] = wsum[std::size_t(v)] > 0 ? Mat3(acc[std::size_t(v)] / wsum[std::size_t(v)]) : Mat3::Zero();
  for (int pass = 0; pass < options.curvatureSmoothingRings; ++pass) {
    std::vector<Mat3> next(static_cast<std::size_t>(nv));
    for (int v = 0; v < nv; ++v) {
      Mat3 s = vertexShape[std::size_t(v)];
      for (const int* u = topo->neighboursBegin(v); u != topo->neighboursEnd(v); ++u) s += vertexShape[std::size_t(*u)];
      next[std::size_t(v)] = s / double(1 + topo->valence(v));
    }
    vertexShape.swap(next);
  }
  faceOnBoundary.assign(std::size_t(nf), 0);
  for (int e = 0; e < topo->numEdges(); ++e)
    if (topo->isBoundaryEdge(e)) {
      boundaryEdges.push_back(topo->edgeVertices(e));
      faceOnBoundary[std::size_t(topo->edgeFaces(e)[0])] = 1;
    }
  faces = ClosestPointTree(mesh);
  boundary = ClosestPointTree(mesh.V, boundaryEdges);
  lo = mesh.V.colwise().minCoeff().transpose();
  hi = mesh.V.colwise().maxCoeff().transpose();
  const double grow = 0.1 * (hi - lo).norm() + meanEdge;
  growLo = lo - Vec3::Constant(grow);
  growHi = hi + Vec3::Constant(grow);
}

MeshSurfaceDomain::MeshSurfaceDomain(const std::string& path, MeshDomainOptions options)
    : MeshSurfaceDomain(readMesh(path), std::move(options), path) {}

MeshSurfaceDomain::MeshSurfaceDomain(const TriangleMesh& mesh, MeshDomainOptions options, const std::string& subject) {
  auto impl = std::make_unique<Impl>();
  impl->subject = subject;
  impl->options = std::move(options);
  impl->build(mesh);
  impl_ = std::move(impl);
}

MeshSurfaceDomain::~MeshSurfaceDomain() = default;

const TriangleMesh& MeshSurfaceDomain::mesh() const { return impl_->mesh; }
const MeshDomainRepair& MeshSurfaceDomain::repair() const { return impl_->repair; }
int MeshSurfaceDomain::boundaryEdgeCount() const { return int(impl_->boundaryEdges.size()); }
const MeshDomainOptions& MeshSurfaceDomain::options() const { return impl_->options; }
MeshSurfaceDomain::Point MeshSurfaceDomain::lowerBound() const { return impl_->lo; }
MeshSurfaceDomain::Point MeshSurfaceDomain::upperBound() const { return impl_->hi; }
double MeshSurfaceDomain::spacing() const { return impl_->meanEdge; }

MeshSurfaceDomain::Location MeshSurfaceDomain::locate(const Point& x) const {
  const ClosestPointTree::Hit h = impl_->faces.closest(x);
  Location l;
  l.face = h.primitive;
  l.bary = h.weights;
  l.position = h.point;
  l.distance = h.distance;
  return l;
}

bool MeshSurfaceDomain::tryProject(const Point& x, Point& out) const {
  if (!x.allFinite()) return false;
  const Location l = locate(x);
  if (l.face < 0) return false;
  out = l.position;
  return true;
}

MeshSurfaceDomain::Point MeshSurfaceDomain::normal(const Point& x) const {
  const Location l = locate(x);
  if (l.face < 0) return Point::UnitX();
  const Vec3 m = impl_->interpolatedNormalRaw(l);
  const double len = m.norm();
  return len > 1e-12 ? Vec3(m / len) : impl_->faceNormal[std::size_t(l.face)];
}

MeshSurfaceDomain::Mat MeshSurfaceDomain::normalJacobian(const Point& x) const {
  const Location l = locate(x);
  if (l.face < 0) return Mat::Zero();
  const Vec3 m = impl_->interpolatedNormalRaw(l);
  const double len = m.norm();
  if (!(len > 1e-12)) return Mat::Zero();
  const Vec3 n = m / len;
  return (Mat::Identity() - n * n.transpose()) * impl_->rawNormalDerivative(l.face) / len;
}

MeshSurfaceDomain::Curvatures MeshSurfaceDomain::principalCurvatures(const Point& x) const {
  const Location l = locate(x);
  if (l.face < 0) return Curvatures::Zero();
  Mat3 T = Mat3::Zero();
  for (int k = 0; k < 3; ++k) T += l.bary[k] * impl_->vertexShape[std::size_t(impl_->mesh.F(l.face, k))];
  const Vec3 n = normal(l.position);
  const auto B = tangentBasis(n);
  const Eigen::Matrix2d G = B.transpose() * T * B;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (G + G.transpose()), Eigen::EigenvaluesOnly);
  return Curvatures(es.eigenvalues()(1), es.eigenvalues()(0));
}

bool MeshSurfaceDomain::isInside(const Point& x) const {
  return x.allFinite() && (x.array() >= impl_->growLo.array()).all() && (x.array() <= impl_->growHi.array()).all();
}

double MeshSurfaceDomain::clampStep(const Point& x, const Point& step) const {
  if (!isInside(x) || !step.allFinite()) return 0;
  double t = 1;
  for (int a = 0; a < 3; ++a) {
    if (x(a) + step(a) > impl_->growHi(a)) t = std::min(t, 0.999 * (impl_->growHi(a) - x(a)) / step(a));
    if (x(a) + step(a) < impl_->growLo(a)) t = std::min(t, 0.999 * (x(a) - impl_->growLo(a)) / -step(a));
  }
  return std::max(t, 0.0);
}

MeshSurfaceDomain::Walk MeshSurfaceDomain::walk(const Point& x, const Point& step) const {
  const Impl& m = *impl_;
  Walk w;
  w.end = locate(x);
  if (w.end.face < 0 || !step.allFinite()) return w;
  w.end.distance = 0;
  int f = w.end.face;
  Vec3 b = w.end.bary;
  const Vec3 nf = m.faceNormal[std::size_t(f)];
  const Vec3 d = step - nf.dot(step) * nf;
  const double length = d.norm();
  w.requested = length;
  if (!(length > 0)) return w;
  Vec3 u = d / length;
  double remaining = length;
  int entered = -1;  // corner opposite the edge the walk came in through
  int stationary = 0;
  for (;;) {
    const auto& G = m.baryGradient[std::size_t(f)];
    const Vec3 rate(G[0].dot(u), G[1].dot(u), G[2].dot(u));
    double tExit = std::numeric_limits<double>::infinity();
    int k = -1;
    for (int i = 0; i < 3; ++i)
      if (i != entered && rate[i] < 0) {
        const double t = std::max(b[i], 0.0) / -rate[i];
        if (t < tExit) {
          tExit = t;
          k = i;
        }
      }
    if (tExit >= remaining) {  // ends inside this face
      b += remaining * rate;
      clampBary(b);
      w.length += remaining;
      break;
    }
    b += tExit * rate;
    b[k] = 0;
    clampBary(b);
    w.length += tExit;
    remaining -= tExit;
    stationary = tExit > 1e-12 * m.meanEdge ? 0 : stationary + 1;
    const int g = m.topo->oppositeFace(f, k);
    if (g < 0) {  // boundary edge: stop just inside it
      w.hitBoundary = true;
      Vec3 p = Vec3::Zero();
      for (int i = 0; i < 3; ++i) p += b[i] * m.vertex(m.mesh.F(f, i));
      const Vec3 centroid = (m.vertex(m.mesh.F(f, 0)) + m.vertex(m.mesh.F(f, 1)) + m.vertex(m.mesh.F(f, 2))) / 3.0;
      const double toCentre = (centroid - p).norm();
      const double eps = toCentre > 0 ? std::min(0.5, m.options.boundaryInset * m.meanEdge / toCentre) : 0.0;
      b = (1 - eps) * b + Vec3::Constant(eps / 3);
      break;
    }
    if (++w.crossings > kMaxCrossings || stationary > kMaxStationaryCrossings) {
      w.stalled = true;
      break;
    }
    // Unfold across the edge (va, vb): keep the components along the edge and across it.
    const int va = m.mesh.F(f, (k + 1) % 3), vb = m.mesh.F(f, (k + 2) % 3);
    const Vec3 A = m.vertex(va), e = (m.vertex(vb) - A).normalized();
    const int ka = m.topo->cornerOf(g, va), kb = m.topo->cornerOf(g, vb), ko = 3 - ka - kb;
    auto across = [&](const Vec3& toVertex) {  // unit vector from the edge toward a vertex, in its face
      const Vec3 r = toVertex - A;
      return Vec3((r - r.dot(e) * e).normalized());
    };
    const Vec3 outOfF = -across(m.vertex(m.mesh.F(f, k)));
    const Vec3 intoG = across(m.vertex(m.mesh.F(g, ko)));
    u = (u.dot(e) * e + u.dot(outOfF) * intoG).normalized();
    Vec3 bg;
    bg[ka] = b[(k + 1) % 3];
    bg[kb] = b[(k + 2) % 3];
    bg[ko] = 0;
    b = bg;
    entered = ko;
    f = g;
  }
  w.end.face = f;
  w.end.bary = b;
  w.end.position = Point::Zero();
  for (int i = 0; i < 3; ++i) w.end.position += b[i] * m.vertex(m.mesh.F(f, i));
  return w;
}

StepResult<3> MeshSurfaceDomain::move(const Point& x, const Point& step) const {
  StepResult<3> r;
  r.position = x;
  r.status = StepStatus::Rejected;
  r.fraction = 0;
  if (!step.allFinite() || !x.allFinite()) return r;
  const ConstraintSet<3>& cs = constraints();
  const bool wasValid = !cs.isViolated(x);
  const double before = wasValid ? 0.0 : cs.minSignedDistance(x);
  double t = cs.limitStep(x, step);
  // The walk follows the surface, the limiter the chord: check the end and halve a few times.
  for (int attempt = 0; attempt < 4 && t > 0; ++attempt, t *= 0.5) {
    const Walk w = walk(x, t * step);
    if (w.end.face < 0) return r;
    const Point y = w.end.position;
    const bool ok = !cs.isViolated(y) || (!wasValid && cs.minSignedDistance(y) > before);
    if (!ok) continue;
    r.position = y;
    r.fraction = t * (w.requested > 0 ? std::min(1.0, w.length / w.requested) : 1.0);
    r.status = t < 1.0 || w.hitBoundary || w.stalled ? StepStatus::Shortened : StepStatus::Accepted;
    return r;
  }
  return r;
}

double MeshSurfaceDomain::distanceToBoundary(const Point& x) const {
  return impl_->boundary.closest(x).distance;
}

void MeshSurfaceDomain::virtualParticles(const Point& x, double maxDistance, std::vector<Point>& out) const {
  SurfaceDomain<3>::virtualParticles(x, maxDistance, out);
  if (impl_->boundaryEdges.empty()) return;
  const ClosestPointTree::Hit h = impl_->boundary.closest(x, maxDistance);
  if (h.primitive >= 0 && h.distance > 0 && h.distance < maxDistance) out.push_back(h.point);
}

bool MeshSurfaceDomain::hasVirtualParticles() const {
  return SurfaceDomain<3>::hasVirtualParticles() || !impl_->boundaryEdges.empty();
}

MeshSurfaceDomain::Point MeshSurfaceDomain::firstParticle() const {
  const Impl& m = *impl_;
  const Vec3 dir = Vec3::Ones().normalized();
  for (int pass = 0; pass < 2; ++pass) {  // interior faces first, then faces on the boundary
    int best = -1;
    double bestScore = -std::numeric_limits<double>::infinity();
    Vec3 bestPoint = Vec3::Zero();
    for (int f = 0; f < m.mesh.numFaces(); ++f) {
      if (pass == 0 && m.faceOnBoundary[std::size_t(f)]) continue;
      const Vec3 c = (m.vertex(m.mesh.F(f, 0)) + m.vertex(m.mesh.F(f, 1)) + m.vertex(m.mesh.F(f, 2))) / 3.0;
      const double s = dir.dot(c);
      if (s > bestScore && isValid(c)) {
        best = f;
        bestScore = s;
        bestPoint = c;
      }
    }
    if (best >= 0) return bestPoint;
  }
  throw NumericalError(m.subject + ": no face of the mesh satisfies the constraints");
}

std::vector<MeshSurfaceDomain::Point> MeshSurfaceDomain::surfaceSamples(std::size_t maxCount) const {
  const Impl& m = *impl_;
  // Vertices off the boundary (particles placed on these start inside an open mesh); all
  // vertices when no interior one is valid.
  std::vector<char> onBoundary(std::size_t(m.mesh.numVertices()), 0);
  for (const auto& e : m.boundaryEdges) onBoundary[std::size_t(e[0])] = onBoundary[std::size_t(e[1])] = 1;
  std::vector<int> valid;
  for (int pass = 0; pass < 2 && valid.empty(); ++pass)
    for (int v = 0; v < m.mesh.numVertices(); ++v)
      if ((pass == 1 || !onBoundary[std::size_t(v)]) && isValid(m.vertex(v))) valid.push_back(v);
  const std::size_t n = valid.size(), take = std::min(n, std::max<std::size_t>(maxCount, 1));
  std::vector<Point> out;
  out.reserve(take);
  for (std::size_t j = 0; j < take; ++j) out.push_back(m.vertex(valid[j * n / take]));
  return out;
}

}  // namespace pssm
