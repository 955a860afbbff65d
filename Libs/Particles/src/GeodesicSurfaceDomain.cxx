#include "pssm/Particles/GeodesicSurfaceDomain.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Geometry>
#include <limits>

#include "pssm/Common/Exceptions.h"
#include "pssm/Mesh/LocatedSurface.h"
#include "pssm/Mesh/GeodesicTable.h"
#include "pssm/Mesh/MeshFIM.h"

namespace pssm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTableSlack = 0.05;

// Whether a trilaterated distance t at the in-plane point y of face frame f, from corner
// distances d, is one a distance function can have: within |y - q_k| of d_k for every corner
// (1-Lipschitz along the face), with a slack of kTableSlack d_k for the table's own errors (FIM
// and the first layer: below 1% on regular meshes). Inconsistent corner distances (a front that
// is not a point source's over this face, or the table's errors on an irregular decimated mesh)
// can put the radical centre anywhere, even next to y; the caller then interpolates the corner
// distances instead.
bool consistent(const FaceFrame& f, const double d[3], const Eigen::Vector2d& y, double t) {
  const Eigen::Vector2d q[3] = {Eigen::Vector2d::Zero(), f.q1, f.q2};
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(t - d[k]) <= (y - q[k]).norm() + kTableSlack * d[k] + 1e-12)) return false;
  return true;
}

}  // namespace

struct GeodesicSurfaceDomain::Impl {
  std::shared_ptr<const LocatedSurface> located;  // mesh, closest-face tree, face frames
  std::vector<long long> rowStart;  // per vertex, into columns / distances
  std::vector<int> columns;         // both halves of the table, each row sorted by column
  std::vector<float> distances;     // parallel to columns
  GeodesicDomainOptions options;
  GeodesicDomainInfo info;

  double lookup(int i, int j) const {
    if (i == j) return 0.0;
    const int* b = columns.data() + rowStart[std::size_t(i)];
    const int* e = columns.data() + rowStart[std::size_t(i) + 1];
    const int* it = std::lower_bound(b, e, j);
    return it != e && *it == j ? double(distances[std::size_t(it - columns.data())]) : kInf;
  }

  // d(v_i, b) for the corners v_i of face fa (first layer); false when a vertex pair is beyond
  // the table.
  bool toPoint(int fa, const Point& b, int fb, double toY[3]) const {
    const TriangleMesh& mesh = located->mesh();
    const FaceFrame& B = located->frame(fb);
    double d[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        d[i][j] = lookup(mesh.F(fa, i), mesh.F(fb, j));
        if (!std::isfinite(d[i][j])) return false;
      }
    const Eigen::Vector2d y2 = B.coords(b);
    const Eigen::Vector3d w = B.wellConditioned ? B.bary(y2) : Eigen::Vector3d::Constant(1.0 / 3);
    const bool trilaterate = options.interpolation == GeodesicInterpolation::Trilateration && B.wellConditioned;
    for (int i = 0; i < 3; ++i) {
      toY[i] = w[0] * d[i][0] + w[1] * d[i][1] + w[2] * d[i][2];
      if (trilaterate) {
        const double t = (B.source(d[i]) - y2).norm();
        if (consistent(B, d[i], y2, t)) toY[i] = t;
      }
    }
    return true;
  }

  Point offset(const Point& a, int fa, const Point& b, int fb) const {
    const FaceFrame& A = located->frame(fa);
    if (fa == fb) {  // inside one face the surface is a plane
      const Point v = a - b, n = A.u.cross(A.v);
      return A.wellConditioned ? Point(v - n.dot(v) * n) : v;
    }
    double toY[3];
    if (!toPoint(fa, b, fb, toY)) return Point::Constant(kInf);  // beyond the table: far
    const Eigen::Vector2d x2 = A.coords(a);
    const bool trilaterate = options.interpolation == GeodesicInterpolation::Trilateration;
    if (!A.wellConditioned) {  // a sliver: the mean distance along the chord
      const double dist = (toY[0] + toY[1] + toY[2]) / 3.0;
      const Point chord = a - b;
      return chord.norm() > 0 ? Point(chord.normalized() * dist) : Point(Point::Zero());
    }
    if (trilaterate) {  // from the virtual source to x: d grad d
      const Eigen::Vector2d src = A.source(toY);
      if (consistent(A, toY, x2, (x2 - src).norm())) return A.lift(x2 - src);
    }
    const Eigen::Vector3d l = A.bary(x2);
    const double dist = l[0] * toY[0] + l[1] * toY[1] + l[2] * toY[2];
    // gradient of the linear interpolant sum_i l_i(x) toY_i in the face plane; it is not a unit
    // vector: keep its direction, with the length d (the sampling entropy reads |offset| as d)
    const Eigen::Vector2d g1 = A.baryInverse.row(0).transpose(), g2 = A.baryInverse.row(1).transpose();
    const Eigen::Vector2d grad = (toY[1] - toY[0]) * g1 + (toY[2] - toY[0]) * g2;
    return grad.norm() > 0 ? Point(dist * A.lift(grad.normalized())) : Point(a - b);
  }
};

GeodesicSurfaceDomain::GeodesicSurfaceDomain(std::shared_ptr<const SurfaceDomain<3>> inner,
                                             const TriangleMesh& surface, const GeodesicDomainOptions& options,
                                             const std::string& subject)
    : inner_(std::move(inner)) {
  if (!inner_) throw InvalidArgument(subject + ": geodesic domain without a domain");
  if (!(options.maxDistance > 0) || !std::isfinite(options.maxDistance))
    throw InvalidArgument(subject + ": geodesic table radius must be positive and finite (got " +
                          std::to_string(options.maxDistance) + ")");
  if (surface.numFaces() == 0 || surface.numVertices() < 3)
    throw InvalidArgument(subject + ": geodesic distances need a surface mesh with faces (the mesh is empty)");
  setConstraints(inner_->constraints());
  const auto t0 = std::chrono::steady_clock::now();
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  try {
    impl->located = std::make_shared<const LocatedSurface>(surface);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(subject + ": geodesic surface mesh: " + e.what());
  }
  const TriangleMesh& m = impl->located->mesh();
  GeodesicDomainInfo& info = impl->info;
  info.vertices = m.numVertices();
  info.faces = m.numFaces();
  info.maxDistance = options.maxDistance;
  double edgeSum = 0;
  for (int f = 0; f < m.numFaces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const double e = (m.V.row(m.F(f, k)) - m.V.row(m.F(f, (k + 1) % 3))).norm();
      edgeSum += e;
      info.maxEdge = std::max(info.maxEdge, e);
    }
  }
  info.meanEdge = edgeSum / (3.0 * m.numFaces());
  info.edge95 = edgeQuantile(m, 0.95);
  info.range = std::max(0.0, 0.9 * options.maxDistance - 2 * info.edge95);
  std::unique_ptr<MeshFIM> fim;
  try {
    fim = std::make_unique<MeshFIM>(m);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(subject + ": geodesic surface mesh: " + e.what());
  }
  {
    const GeodesicTable table = GeodesicTable::build(*fim, options.maxDistance);
    info.storedPairs = static_cast<long long>(table.numStoredPairs());
    info.tableBytes = static_cast<long long>(table.memoryBytes());
    info.unconvergedRows = table.unconvergedRows();
    const int n = table.numVertices();
    std::vector<long long> count(std::size_t(n) + 1, 0);
    for (int i = 0; i < n; ++i)
      table.forEachInRow(i, [&](int j, double) {
        ++count[std::size_t(i)];
        ++count[std::size_t(j)];
      });
    impl->rowStart.assign(std::size_t(n) + 1, 0);
    for (int i = 0; i < n; ++i) impl->rowStart[std::size_t(i) + 1] = impl->rowStart[std::size_t(i)] + count[std::size_t(i)];
    std::vector<std::pair<int, float>> entries(std::size_t(impl->rowStart.back()));
    std::vector<long long> fill(impl->rowStart.begin(), impl->rowStart.end() - 1);
    for (int i = 0; i < n; ++i)
      table.forEachInRow(i, [&](int j, double d) {
        entries[std::size_t(fill[std::size_t(i)]++)] = {j, float(d)};
        entries[std::size_t(fill[std::size_t(j)]++)] = {i, float(d)};
      });
    impl->columns.resize(entries.size());
    impl->distances.resize(entries.size());
    for (int i = 0; i < n; ++i) {
      const auto b = entries.begin() + impl->rowStart[std::size_t(i)], e = entries.begin() + impl->rowStart[std::size_t(i) + 1];
      std::sort(b, e, [](const std::pair<int, float>& x, const std::pair<int, float>& y) { return x.first < y.first; });
      for (auto it = b; it != e; ++it) {
        impl->columns[std::size_t(it - entries.begin())] = it->first;
        impl->distances[std::size_t(it - entries.begin())] = it->second;
      }
    }
  }
  info.lookupBytes = static_cast<long long>(impl->columns.size() * (sizeof(int) + sizeof(float)) +
                                            impl->rowStart.size() * sizeof(long long));
  info.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  impl_ = std::move(impl);
}

GeodesicSurfaceDomain::~GeodesicSurfaceDomain() = default;

double GeodesicSurfaceDomain::edgeQuantile(const TriangleMesh& m, double q) {
  std::vector<double> e;
  e.reserve(std::size_t(3 * m.numFaces()));
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) e.push_back((m.V.row(m.F(f, k)) - m.V.row(m.F(f, (k + 1) % 3))).norm());
  if (e.empty()) return 0.0;
  const std::size_t at = std::min(e.size() - 1, std::size_t(std::max(0.0, q) * double(e.size() - 1) + 0.5));
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(at), e.end());
  return e[at];
}

int GeodesicSurfaceDomain::locateKey(const Point& x) const { return impl_->located->locate(x); }

int GeodesicSurfaceDomain::locateKey(const Point& x, int hint) const { return impl_->located->locate(x, hint); }

bool GeodesicSurfaceDomain::distanceSource(const Point& a, int keyA, const Point& b, int keyB, Point& source,
                                           Point& planeNormal) const {
  const Impl& m = *impl_;
  if (m.options.interpolation != GeodesicInterpolation::Trilateration || keyA < 0 || keyB < 0 ||
      keyA >= m.info.faces || keyB >= m.info.faces)
    return false;
  const FaceFrame& A = m.located->frame(keyA);
  if (!A.wellConditioned) return false;
  planeNormal = A.u.cross(A.v);
  if (keyA == keyB) {
    source = b;
    return true;
  }
  double toY[3];
  if (!m.toPoint(keyA, b, keyB, toY)) return false;
  const Eigen::Vector2d s2 = A.source(toY), a2 = A.coords(a);
  if (!consistent(A, toY, a2, (a2 - s2).norm())) return false;  // the offset interpolates instead
  source = A.origin + A.lift(s2);
  return true;
}

double GeodesicSurfaceDomain::distance(const Point& a, const Point& b) const {
  return distanceOffset(a, b).norm();
}

GeodesicSurfaceDomain::Point GeodesicSurfaceDomain::distanceOffset(const Point& a, const Point& b) const {
  const int ka = locateKey(a), kb = locateKey(b);
  if (ka < 0 || kb < 0) return a - b;
  return chordBlend(a, b, impl_->offset(a, ka, b, kb));
}

GeodesicSurfaceDomain::Point GeodesicSurfaceDomain::distanceOffset(const Point& a, int keyA, const Point& b, int keyB) const {
  if (keyA < 0 || keyB < 0 || keyA >= impl_->info.faces || keyB >= impl_->info.faces) return a - b;
  return chordBlend(a, b, impl_->offset(a, keyA, b, keyB));
}

GeodesicSurfaceDomain::Point GeodesicSurfaceDomain::chordBlend(const Point& a, const Point& b,
                                                               const Point& tableOffset) const {
  const double t = impl_->options.chordTolerance;
  if (!(t > 0)) return tableOffset;
  const Point chord = a - b;
  const double c2 = chord.squaredNorm(), g2 = tableOffset.squaredNorm();
  if (!std::isfinite(g2)) return tableOffset;  // beyond the table: far
  const double lo = (1 + t) * (1 + t), hi = (1 + 2 * t) * (1 + 2 * t);
  if (g2 <= lo * c2) return chord;
  if (g2 >= hi * c2) return tableOffset;
  const double c = std::sqrt(c2), g = std::sqrt(g2);
  const double u = (g / c - 1 - t) / t, w = u * u * (3 - 2 * u);  // smoothstep of the excess in (t, 2t)
  // length and direction blended apart (the two offsets point differently: the chord leaves the
  // surface, the table's offset lies in the face plane), so the length stays between c and g
  const Point dir = (1 - w) * chord / c + w * tableOffset / g;
  const double n = dir.norm();
  return ((1 - w) * c + w * g) * (n > 0 ? Point(dir / n) : Point(chord / c));
}

void GeodesicSurfaceDomain::refineNeighbors(const Point& x, double radius, const PositionsD<3>& positions,
                                            std::vector<Neighbor>& found) const {
  const int kx = locateKey(x);
  std::size_t kept = 0;
  for (const Neighbor& nb : found) {
    const Point y = positions.row(nb.index).transpose();
    const int ky = locateKey(y);
    const double d = (kx < 0 || ky < 0) ? (x - y).norm() : chordBlend(x, y, impl_->offset(x, kx, y, ky)).norm();
    if (d < radius) found[kept++] = {nb.index, d};
  }
  found.resize(kept);
}

double GeodesicSurfaceDomain::intrinsicRange() const { return impl_->info.range; }
const TriangleMesh& GeodesicSurfaceDomain::surface() const { return impl_->located->mesh(); }
std::shared_ptr<const LocatedSurface> GeodesicSurfaceDomain::locatedSurface() const { return impl_->located; }
const GeodesicDomainInfo& GeodesicSurfaceDomain::info() const { return impl_->info; }
const GeodesicDomainOptions& GeodesicSurfaceDomain::options() const { return impl_->options; }

GeodesicSurfaceDomain::GapCount GeodesicSurfaceDomain::gapInteractions(const PositionsD<3>& positions,
                                                                        const std::vector<double>& radii,
                                                                        bool geodesicRun) const {
  const int n = int(positions.rows());
  if (radii.size() != std::size_t(n))
    throw InvalidArgument("gap interactions: " + std::to_string(radii.size()) + " radii for " + std::to_string(n) +
                          " particles");
  std::vector<int> keys(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) keys[std::size_t(i)] = locateKey(positions.row(i).transpose());
  GapCount c;
  for (int i = 0; i < n; ++i) {
    const double r = radii[std::size_t(i)], range = impl_->info.range;
    const Point a = positions.row(i).transpose();
    bool usesGap = !geodesicRun;
    if (geodesicRun && !(r <= range)) {  // cut at the range unless nobody is within it
      usesGap = true;
      for (int j = 0; j < n && usesGap; ++j) {
        const Point b = positions.row(j).transpose();
        if (j == i || !((a - b).norm() < range) || keys[std::size_t(i)] < 0 || keys[std::size_t(j)] < 0) continue;
        if (distanceOffset(a, keys[std::size_t(i)], b, keys[std::size_t(j)]).norm() < range) usesGap = false;
      }
    }
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const Point b = positions.row(j).transpose();
      const double e = (a - b).norm();
      if (!(e < r) || !(e > 0)) continue;
      ++c.interactions;
      const int ki = keys[std::size_t(i)], kj = keys[std::size_t(j)];
      if (ki < 0 || kj < 0) continue;
      const Point table = impl_->offset(a, ki, b, kj);  // the table's detour decides what a gap is
      const double d = table.norm();
      if (d > r && d > 1.5 * e) {
        ++c.acrossGap;
        // used: by a Euclidean update, or by a geodesic one whose pair distance (the chord blend
        // of a detour below 1 + 2t) is within the radius
        if (usesGap || chordBlend(a, b, table).norm() < r) ++c.acrossGapUsed;
      }
    }
  }
  return c;
}

}  // namespace pssm
