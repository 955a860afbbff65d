// Box-bump shapes: a box (a rectangle in 2D) of fixed size with one round bump on its top face
// whose position is drawn per shape. Ground truth follows the bump: points on the bump at fixed
// angles, points on the top face at fixed fractions between the bump and the face boundary.
#include <algorithm>
#include <cmath>

#include "FamilyInternal.h"

namespace pssm::generate {

using detail::centerOf;
using detail::allocate;
using detail::gridCounts;
using detail::num;

namespace {

PointMatrix contourPoints2D(const BoxBump<2>& s, int n) {
  const double A = s.halfExtents()[0], B = s.halfExtents()[1], rho = s.bumpRadius();
  const Point<2> c = s.center(), b = s.bumpCenter();
  const std::vector<int> k = allocate(n, {2 * A, 2 * B, A - rho, M_PI * rho, A - rho, 2 * B});
  PointMatrix p(n, 2);
  int row = 0;
  auto put = [&](double x, double y) {
    p(row, 0) = x;
    p(row, 1) = y;
    ++row;
  };
  for (int piece = 0; piece < 6; ++piece)
    for (int i = 0; i < k[piece]; ++i) {
      const double u = (i + 0.5) / k[piece];
      switch (piece) {
        case 0: put(c.x() - A + 2 * A * u, c.y() - B); break;                      // bottom
        case 1: put(c.x() + A, c.y() - B + 2 * B * u); break;                      // right
        case 2: put(c.x() + A + u * (b.x() + rho - c.x() - A), c.y() + B); break;  // top, right of bump
        case 3: put(b.x() + rho * std::cos(M_PI * u), b.y() + rho * std::sin(M_PI * u)); break;  // bump
        case 4: put(b.x() - rho + u * (c.x() - A - b.x() + rho), c.y() + B); break;              // top, left
        default: put(c.x() - A, c.y() + B - 2 * B * u); break;                                    // left
      }
    }
  return p;
}

PointMatrix surfacePoints3D(const BoxBump<3>& s, int n) {
  const Vector3 h = s.halfExtents(), c = s.center(), b = s.bumpCenter();
  const double A = h.x(), B = h.y(), C = h.z(), rho = s.bumpRadius();
  const std::vector<int> k =
      allocate(n, {4 * A * B, 4 * B * C, 4 * B * C, 4 * A * C, 4 * A * C, 4 * A * B - M_PI * rho * rho, 2 * M_PI * rho * rho});
  std::vector<Vector3> pts;
  // five flat faces: (axis u, axis v, fixed axis, side)
  const int faces[5][4] = {{0, 1, 2, -1}, {1, 2, 0, +1}, {1, 2, 0, -1}, {0, 2, 1, +1}, {0, 2, 1, -1}};
  for (int f = 0; f < 5; ++f) {
    const int au = faces[f][0], av = faces[f][1], aw = faces[f][2], side = faces[f][3];
    int nu, nv;
    gridCounts(k[f], 2 * h[au], 2 * h[av], nu, nv);
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        Vector3 p = c;
        p[au] += -h[au] + 2 * h[au] * (i + 0.5) / nu;
        p[av] += -h[av] + 2 * h[av] * (j + 0.5) / nv;
        p[aw] += side * h[aw];
        pts.push_back(p);
      }
  }
  // top face outside the bump: polar coordinates around the bump foot, fraction lambda of the way
  // from the bump's rim to the face boundary along direction phi
  const double bx = b.x() - c.x(), by = b.y() - c.y();
  const double width = std::sqrt(4 * A * B / M_PI) - rho, circumference = 2 * M_PI * (rho + 0.5 * width);
  int nl = 0, nphi = 0;
  if (k[5] > 0) {
    nl = std::max(1, static_cast<int>(std::lround(std::sqrt(k[5] * width / circumference))));
    nphi = std::max(1, static_cast<int>(std::lround(static_cast<double>(k[5]) / nl)));
  }
  for (int j = 0; j < nphi; ++j) {
    const double phi = 2 * M_PI * (j + 0.5) / nphi, cx = std::cos(phi), cy = std::sin(phi);
    const double tx = cx > 0 ? (A - bx) / cx : (cx < 0 ? (-A - bx) / cx : 1e300);
    const double ty = cy > 0 ? (B - by) / cy : (cy < 0 ? (-B - by) / cy : 1e300);
    const double d = std::min(tx, ty);
    for (int l = 0; l < nl; ++l) {
      const double radius = rho + (l + 0.5) / nl * (d - rho);
      pts.push_back(Vector3(b.x() + radius * cx, b.y() + radius * cy, c.z() + C));
    }
  }
  const PointMatrix dome = fibonacciSphere(k[6], true);
  for (Eigen::Index i = 0; i < dome.rows(); ++i) pts.push_back(b + rho * dome.row(i).transpose());
  PointMatrix out(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return out;
}

}  // namespace

void drawBoxBumps(const GenerateOptions& o, Random& rng, Cohort& c) {
  const bool flat = o.family == Family::BoxBump2D;
  const int dim = flat ? 2 : 3, n = o.count;
  const std::string prefix = o.prefix.empty() ? familyName(o.family) : o.prefix;
  c.valueColumns = flat ? std::vector<std::string>{"bump_x"} : std::vector<std::string>{"bump_x", "bump_y"};
  const double rho = o.bumpRadius;
  std::vector<double> half(3);
  for (int a = 0; a < dim; ++a) half[a] = 0.5 * o.boxSize[static_cast<size_t>(a)];
  const double range0 = o.bumpRange.empty() ? 0.0 : o.bumpRange[0];
  const double range1 = o.bumpRange.size() > 1 ? o.bumpRange[1] : 0.0;
  // the bump must stay inside the top face and must not reach the bottom
  if (!(range0 + rho < half[0]) || (!flat && !(range1 + rho < half[1])) || !(rho < 2 * half[dim - 1]))
    throw InvalidArgument("box-bump: a bump of radius " + num(rho) + " moved by up to " + num(range0) +
                          (flat ? "" : " x " + num(range1)) +
                          " leaves the top face of the box; reduce <bump_radius> or <bump_range>, or enlarge <box_size>");
  for (int k = 0; k < n; ++k) {
    ShapeRecord r;
    r.name = shapeName(prefix, k, n);
    r.group = groupOf(k, n, o.groups);
    const double sx = detail::uniform(rng, -range0, range0);
    const double sy = flat ? 0.0 : detail::uniform(rng, -range1, range1);
    if (flat) {
      const Point<2> ctr = centerOf<2>(o), h(half[0], half[1]);
      const Point<2> bump = ctr + Point<2>(sx, half[1]);
      auto shape = std::make_shared<BoxBump<2>>(ctr, h, bump, rho);
      r.points = contourPoints2D(*shape, o.groundTruthPoints);
      r.values = {sx};
      r.shape2 = shape;
    } else {
      const Vector3 ctr = centerOf<3>(o), h(half[0], half[1], half[2]);
      const Vector3 bump = ctr + Vector3(sx, sy, half[2]);
      auto shape = std::make_shared<BoxBump<3>>(ctr, h, bump, rho);
      r.points = surfacePoints3D(*shape, o.groundTruthPoints);
      r.values = {sx, sy};
      r.shape3 = shape;
    }
    c.shapes.push_back(std::move(r));
  }
}

}  // namespace pssm::generate
