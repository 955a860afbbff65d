// Fingered palms (issue 9, item 4): a palm with K elongated fingers whose lengths, radii, spread
// angles and curls are drawn per shape, narrow gaps between neighbouring fingers, smoothly blended
// into the palm. Ground truth: fixed part-local parameters (outline pieces in 2D, lattices per part
// in 3D), each projected numerically onto the zero level set of the blended implicit function.
// See docs/algorithms/synthetic-cohorts.md, section fingers_2d / fingers_3d.
#include <algorithm>
#include <cmath>
#include <functional>

#include "FamilyInternal.h"

namespace pssm::generate {

using detail::allocate;
using detail::centerOf;
using detail::gridCounts;
using detail::num;

namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr int kMaxAttempts = 1000;

// The palm in the x-y plane: centre, half extents, in-plane corner radius.
struct PalmFrame {
  double cx = 0, cy = 0, W = 0, H = 0, rho = 0;
  double top() const { return cy + H; }
  double flat() const { return W - rho; }  // half length of the straight part of the top edge
};

Vector2 offsetPoint(const FingerAxis& f, double offset, double t) { return f.point(t) + offset * f.rightNormal(t); }

// Arc length at which the curve axis + offset * right normal crosses the palm top (bisection; the
// curve's height grows monotonically because its direction stays within 75 degrees of +y and
// r |kappa| <= 1/2, both validated); -1 if it never leaves the palm.
double topCrossing(const FingerAxis& f, double offset, double top) {
  auto height = [&](double t) { return offsetPoint(f, offset, t).y() - top; };
  double lo = 0, hi = f.length;
  if (height(lo) >= 0) return 0;
  if (height(hi) <= 0) return -1;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * f.length; ++it) {
    const double mid = 0.5 * (lo + hi);
    (height(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Smallest distance between the surfaces of fingers a and b: the distance from a's axis to b's
// axis (exact point-to-curve distance along 512 samples of a, refined by golden section around the
// best sample) minus both radii.
double fingerGap(const FingerAxis& a, const FingerAxis& b) {
  auto dist = [&](double t) { return b.distance(a.point(t), 0.0); };
  const int n = 512;
  int best = 0;
  double bestValue = dist(0);
  for (int j = 1; j <= n; ++j) {
    const double v = dist(a.length * j / n);
    if (v < bestValue) bestValue = v, best = j;
  }
  double lo = a.length * std::max(0, best - 1) / n, hi = a.length * std::min(n, best + 1) / n;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = dist(x1), f2 = dist(x2);
  for (int it = 0; it < 100 && hi - lo > 1e-12 * a.length; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = dist(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = dist(x2);
    }
  }
  return std::min({bestValue, f1, f2}) - a.radius - b.radius;
}

// Why a drawn layout is invalid (empty when it is valid); `smallest` gets the smallest gap
// between neighbouring fingers.
std::string layoutProblem(const std::vector<FingerAxis>& fingers, const PalmFrame& palm, double minGap,
                          double& smallest) {
  smallest = 1e300;
  const size_t K = fingers.size();
  std::vector<double> left(K), right(K);  // x where each finger's sides cross the palm top
  for (size_t i = 0; i < K; ++i) {
    const FingerAxis& f = fingers[i];
    const double tl = topCrossing(f, -f.radius, palm.top()), tr = topCrossing(f, f.radius, palm.top());
    if (tl < 0 || tr < 0) return "finger " + std::to_string(i + 1) + " does not leave the palm";
    left[i] = offsetPoint(f, -f.radius, tl).x();
    right[i] = offsetPoint(f, f.radius, tr).x();
  }
  if (!(left[0] > palm.cx - palm.flat()) || !(right[K - 1] < palm.cx + palm.flat()))
    return "an outer finger leaves the palm beyond the straight part of its top edge";
  for (size_t i = 0; i + 1 < K; ++i)
    if (!(right[i] < left[i + 1]))
      return "fingers " + std::to_string(i + 1) + " and " + std::to_string(i + 2) + " meet at the palm top";
  std::string problem;
  for (size_t i = 0; i < K; ++i)
    for (size_t j = i + 1; j < K; ++j) {
      const double gap = fingerGap(fingers[i], fingers[j]);
      if (j == i + 1) smallest = std::min(smallest, gap);
      if (gap < minGap && problem.empty())
        problem = "fingers " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + " are " + num(gap) +
                  " apart (< <finger_min_gap> " + num(minGap) + ")";
    }
  return problem;
}

// Per-shape draw parameters of group g (lengths, radii, curls as [min, max]).
struct GroupRanges {
  double lengthMin, lengthMax, radiusMin, radiusMax, curlMin, curlMax, spread, angleRange;
};

GroupRanges rangesOf(const GenerateOptions& o, int g) {
  using detail::groupValue;
  return {groupValue(o.fingerLength, g, 2, 0), groupValue(o.fingerLength, g, 2, 1),
          groupValue(o.fingerRadius, g, 2, 0), groupValue(o.fingerRadius, g, 2, 1),
          groupValue(o.fingerCurl, g, 2, 0),   groupValue(o.fingerCurl, g, 2, 1),
          groupValue(o.fingerSpread, g, 1, 0), groupValue(o.fingerAngleRange, g, 1, 0)};
}

// Nominal angle of finger i of K (degrees): a fan, leftmost finger tilted most to the left.
double nominalAngle(int i, int K, double spread) { return (0.5 * (K - 1) - i) * spread; }

FingerAxis makeFinger(const GenerateOptions& o, const PalmFrame& palm, int i, double L, double r, double angleDeg,
                      double curlDeg) {
  FingerAxis f;
  // base buried one radius below the palm top, so the finger's round end lies inside the palm
  f.base = Vector2(palm.cx + (i - 0.5 * (o.fingerCount - 1)) * o.fingerPitch, palm.top() - r);
  f.length = L;
  f.radius = r;
  f.angle = angleDeg * kDegree;
  f.curl = curlDeg * kDegree;
  return f;
}

// ---- projection onto the zero level set ----------------------------------------------------

// From `guide` (on the surface of one part, so value <= 0 up to rounding) along the gradient of the
// blended function (central differences; falls back to `normal`), find the first sign change
// within `maxMove` by marching in steps of maxMove / 32 and bisect it to 1e-13 * scale.
template <unsigned D>
bool projectToSurface(const FingeredPalm<D>& s, const Point<D>& guide, const Point<D>& normal, double maxMove,
                      double scale, Point<D>& out) {
  const double f0 = s.value(guide);
  if (f0 == 0) {
    out = guide;
    return true;
  }
  Point<D> grad;
  const double h = 1e-7 * scale;
  for (unsigned a = 0; a < D; ++a) {
    Point<D> e = Point<D>::Zero();
    e[a] = h;
    grad[a] = (s.value(guide + e) - s.value(guide - e)) / (2 * h);
  }
  Point<D> dir = grad.norm() > 1e-3 ? Point<D>(grad.normalized()) : normal;
  if (f0 > 0) dir = -dir;
  const bool inside0 = f0 <= 0;
  const double step = maxMove / 32;
  double t0 = 0;
  for (int i = 1; i <= 32; ++i) {
    double t1 = i * step;
    if ((s.value(guide + t1 * dir) <= 0) == inside0) {
      t0 = t1;
      continue;
    }
    for (int it = 0; it < 200 && t1 - t0 > 1e-13 * scale; ++it) {
      const double mid = 0.5 * (t0 + t1);
      ((s.value(guide + mid * dir) <= 0) == inside0 ? t0 : t1) = mid;
    }
    out = guide + 0.5 * (t0 + t1) * dir;
    return std::fabs(s.value(out)) <= 1e-9 * scale;
  }
  return false;
}

struct Guide {
  Vector3 point = Vector3::Zero(), normal = Vector3::Zero();  // 2D: z = 0
};

// ---- 2D: the outline as pieces, counterclockwise from the palm's bottom-left corner ----------

struct Piece {
  double length;
  std::function<Guide(double)> at;  // fraction u in (0, 1) along the piece -> guide
};

Guide guide2(const Vector2& p, const Vector2& n) {
  Guide g;
  g.point << p, 0;
  g.normal << n, 0;
  return g;
}

std::vector<Piece> outlinePieces(const FingeredPalm<2>& s) {
  const Vector2 c = s.center();
  const double W = s.palmHalf()[0], H = s.palmHalf()[1], rho = s.rounding(), top = c.y() + H;
  const std::vector<FingerAxis>& F = s.fingers();
  const int K = static_cast<int>(F.size());
  std::vector<Piece> pieces;
  auto line = [&](Vector2 a, Vector2 b, Vector2 n) {
    pieces.push_back({(b - a).norm(), [a, b, n](double u) { return guide2(a + u * (b - a), n); }});
  };
  auto arc = [&](Vector2 o, double from, double to) {
    pieces.push_back({rho * std::fabs(to - from), [o, from, to, rho](double u) {
                        const double a = from + u * (to - from);
                        const Vector2 n(std::cos(a), std::sin(a));
                        return guide2(o + rho * n, n);
                      }});
  };
  const Vector2 up(0, 1);
  std::vector<double> tl(K), tr(K);
  for (int i = 0; i < K; ++i) {
    tl[i] = topCrossing(F[i], -F[i].radius, top);
    tr[i] = topCrossing(F[i], F[i].radius, top);
  }
  auto cornerX = [&](int i, int side) {
    return offsetPoint(F[i], side * F[i].radius, side > 0 ? tr[i] : tl[i]).x();
  };
  line({c.x() - W + rho, c.y() - H}, {c.x() + W - rho, c.y() - H}, {0, -1});      // bottom
  arc({c.x() + W - rho, c.y() - H + rho}, -0.5 * M_PI, 0);                          // bottom right
  line({c.x() + W, c.y() - H + rho}, {c.x() + W, c.y() + H - rho}, {1, 0});        // right
  arc({c.x() + W - rho, c.y() + H - rho}, 0, 0.5 * M_PI);                           // top right
  line({c.x() + W - rho, top}, {cornerX(K - 1, +1), top}, up);                      // top, right of the fingers
  for (int i = K - 1; i >= 0; --i) {
    const FingerAxis f = F[i];
    const double r = f.radius, kappa = f.curvature();
    const double a = tr[i], b = tl[i];
    // right side from the palm top to the tip (offset curve length (L - t)(1 + r kappa))
    pieces.push_back({(f.length - a) * (1 + r * kappa), [f, a](double u) {
                        const double t = a + u * (f.length - a);
                        return guide2(offsetPoint(f, f.radius, t), f.rightNormal(t));
                      }});
    // tip: half circle from the right normal through the tangent to the left normal
    pieces.push_back({M_PI * r, [f](double u) {
                        const double al = M_PI * u;
                        const Vector2 n = std::cos(al) * f.rightNormal(f.length) + std::sin(al) * f.tangent(f.length);
                        return guide2(f.point(f.length) + f.radius * n, n);
                      }});
    // left side from the tip back to the palm top
    pieces.push_back({(f.length - b) * (1 - r * kappa), [f, b](double u) {
                        const double t = f.length - u * (f.length - b);
                        return guide2(offsetPoint(f, -f.radius, t), -f.rightNormal(t));
                      }});
    if (i > 0) line({cornerX(i, -1), top}, {cornerX(i - 1, +1), top}, up);  // gap to the next finger
  }
  line({cornerX(0, -1), top}, {c.x() - W + rho, top}, up);  // top, left of the fingers
  arc({c.x() - W + rho, c.y() + H - rho}, 0.5 * M_PI, M_PI);                  // top left
  line({c.x() - W, c.y() + H - rho}, {c.x() - W, c.y() - H + rho}, {-1, 0});  // left
  arc({c.x() - W + rho, c.y() - H + rho}, M_PI, 1.5 * M_PI);                  // bottom left
  return pieces;
}

std::vector<Guide> guides2D(const FingeredPalm<2>& s, const std::vector<int>& counts) {
  const std::vector<Piece> pieces = outlinePieces(s);
  std::vector<Guide> out;
  for (size_t p = 0; p < pieces.size(); ++p)
    for (int j = 0; j < counts[p]; ++j) out.push_back(pieces[p].at((j + 0.5) / counts[p]));
  return out;
}

std::vector<int> counts2D(const FingeredPalm<2>& reference, int n) {
  std::vector<double> lengths;
  for (const Piece& p : outlinePieces(reference)) lengths.push_back(p.length);
  return allocate(n, lengths);
}

// ---- 3D: lattices per part ----------------------------------------------------------------

// Counts of the 3D lattices (taken from the reference shape, the same for every shape).
struct Lattice3D {
  int faceU = 0, faceV = 0, rimS = 0, rimPsi = 0;
  std::vector<int> tubeT, tubePhi, tip;
};

// The rim's base curve: the rounded rectangle at distance T around the palm's core rectangle
// [-a, a] x [-b, b] (z = 0), by arc length s in [0, 4a + 4b + 2 pi T), counterclockwise from the
// bottom-left end of the bottom edge. Gives the nearest core point q and the outward normal m.
void rimFrame(double a, double b, double T, double s, Vector2& q, Vector2& m) {
  const double quarter = 0.5 * M_PI * T;
  const double seg[8] = {2 * a, quarter, 2 * b, quarter, 2 * a, quarter, 2 * b, quarter};
  const Vector2 corner[4] = {{a, -b}, {a, b}, {-a, b}, {-a, -b}};
  int k = 0;
  while (k < 7 && s >= seg[k]) s -= seg[k++];
  const double u = seg[k] > 0 ? s / seg[k] : 0;
  switch (k) {
    case 0: q = {-a + 2 * a * u, -b}, m = {0, -1}; return;
    case 2: q = {a, -b + 2 * b * u}, m = {1, 0}; return;
    case 4: q = {a - 2 * a * u, b}, m = {0, 1}; return;
    case 6: q = {-a, b - 2 * b * u}, m = {-1, 0}; return;
    default: {
      const int c = k / 2;  // corner arcs start at -90, 0, 90, 180 degrees
      const double angle = (c - 1) * 0.5 * M_PI + 0.5 * M_PI * u;
      q = corner[c];
      m = {std::cos(angle), std::sin(angle)};
    }
  }
}

Lattice3D lattice3D(const FingeredPalm<3>& ref, int n) {
  const double W = ref.palmHalf()[0], H = ref.palmHalf()[1], T = ref.palmHalf()[2];
  const double a = W - T, b = H - T, top = ref.center()[1] + H;
  const double perimeter = 4 * a + 4 * b + 2 * M_PI * T;
  std::vector<double> weights = {4 * a * b, 4 * a * b, M_PI * T * (4 * a + 4 * b) + 4 * M_PI * T * T};
  std::vector<double> visible;
  for (const auto& f : ref.fingers()) {
    const double t0 = std::max(0.0, topCrossing(f, 0, top));
    visible.push_back(f.length - t0);
    weights.push_back(2 * M_PI * f.radius * (f.length - t0));
    weights.push_back(2 * M_PI * f.radius * f.radius);
  }
  const std::vector<int> k = allocate(n, weights);
  Lattice3D L;
  gridCounts(k[0], 2 * a, 2 * b, L.faceU, L.faceV);
  gridCounts(k[2], perimeter, M_PI * T, L.rimS, L.rimPsi);
  for (size_t i = 0; i < ref.fingers().size(); ++i) {
    int nt, nphi;
    gridCounts(k[3 + 2 * i], visible[i], 2 * M_PI * ref.fingers()[i].radius, nt, nphi);
    L.tubeT.push_back(nt);
    L.tubePhi.push_back(nphi);
    L.tip.push_back(k[4 + 2 * i]);
  }
  return L;
}

std::vector<Guide> guides3D(const FingeredPalm<3>& s, const Lattice3D& L) {
  const Vector3 c = s.center();
  const double W = s.palmHalf()[0], H = s.palmHalf()[1], T = s.palmHalf()[2];
  const double a = W - T, b = H - T, top = c.y() + H;
  std::vector<Guide> out;
  for (int side : {+1, -1})  // top face, then bottom face
    for (int j = 0; j < L.faceV; ++j)
      for (int i = 0; i < L.faceU; ++i) {
        Guide g;
        g.point = c + Vector3(-a + 2 * a * (i + 0.5) / L.faceU, -b + 2 * b * (j + 0.5) / L.faceV, side * T);
        g.normal = Vector3(0, 0, side);
        out.push_back(g);
      }
  const double perimeter = 4 * a + 4 * b + 2 * M_PI * T;
  for (int j = 0; j < L.rimPsi; ++j)
    for (int i = 0; i < L.rimS; ++i) {
      Vector2 q, m;
      rimFrame(a, b, T, perimeter * (i + 0.5) / L.rimS, q, m);
      const double psi = -0.5 * M_PI + M_PI * (j + 0.5) / L.rimPsi;
      Guide g;
      g.normal = Vector3(std::cos(psi) * m.x(), std::cos(psi) * m.y(), std::sin(psi));
      g.point = c + Vector3(q.x(), q.y(), 0) + T * g.normal;
      out.push_back(g);
    }
  for (size_t k = 0; k < s.fingers().size(); ++k) {
    const FingerAxis& f = s.fingers()[k];
    const double t0 = std::max(0.0, topCrossing(f, 0, top));
    auto radial = [&](double t, double phi) {
      const Vector2 n = f.rightNormal(t);
      return Vector3(std::cos(phi) * n.x(), std::cos(phi) * n.y(), std::sin(phi));
    };
    for (int j = 0; j < L.tubeT[k]; ++j)
      for (int i = 0; i < L.tubePhi[k]; ++i) {
        const double t = t0 + (f.length - t0) * (j + 0.5) / L.tubeT[k];
        Guide g;
        g.normal = radial(t, 2 * M_PI * (i + 0.5) / L.tubePhi[k]);
        const Vector2 p = f.point(t);
        g.point = Vector3(p.x(), p.y(), c.z()) + f.radius * g.normal;
        out.push_back(g);
      }
    const PointMatrix cap = fibonacciSphere(L.tip[k], true);
    const Vector2 n = f.rightNormal(f.length), d = f.tangent(f.length), e = f.point(f.length);
    for (Eigen::Index i = 0; i < cap.rows(); ++i) {
      Guide g;
      g.normal = cap(i, 0) * Vector3(n.x(), n.y(), 0) + cap(i, 1) * Vector3::UnitZ() + cap(i, 2) * Vector3(d.x(), d.y(), 0);
      g.point = Vector3(e.x(), e.y(), c.z()) + f.radius * g.normal;
      out.push_back(g);
    }
  }
  return out;
}

}  // namespace

void drawFingers(const GenerateOptions& o, Random& rng, Cohort& c) {
  const bool flat = o.family == Family::Fingers2D;
  const int n = o.count, K = o.fingerCount;
  const std::string prefix = o.prefix.empty() ? familyName(o.family) : o.prefix;
  const Vector3 ctr3 = centerOf<3>(o);
  PalmFrame palm;
  palm.cx = ctr3.x();
  palm.cy = ctr3.y();
  palm.W = 0.5 * o.palmSize[0];
  palm.H = 0.5 * o.palmSize[1];
  palm.rho = flat ? o.palmCornerRadius : 0.5 * o.palmSize[2];
  for (int i = 0; i < K; ++i)
    for (const char* col : {"finger_length_", "finger_radius_", "finger_angle_", "finger_curl_"})
      c.valueColumns.push_back(col + std::to_string(i + 1));
  if (K > 1) c.valueColumns.push_back("min_gap");

  auto build = [&](const std::vector<FingerAxis>& fingers, ShapeRecord& r) {
    if (flat) {
      r.shape2 = std::make_shared<FingeredPalm<2>>(Point<2>(palm.cx, palm.cy), Point<2>(palm.W, palm.H), palm.rho,
                                                   fingers, o.fingerBlend);
    } else {
      r.shape3 = std::make_shared<FingeredPalm<3>>(ctr3, Vector3(palm.W, palm.H, palm.rho), palm.rho, fingers,
                                                   o.fingerBlend);
    }
  };

  // draws, serially, in a fixed order: per shape, per finger: length, radius, angle, curl;
  // a layout with a gap below <finger_min_gap> (or a finger outside the palm's top edge) is
  // drawn again as a whole
  int redrawn = 0;
  double smallestGap = 1e300;
  for (int k = 0; k < n; ++k) {
    ShapeRecord r;
    r.name = shapeName(prefix, k, n);
    r.group = groupOf(k, n, o.groups);
    const GroupRanges g = rangesOf(o, r.group);
    std::vector<FingerAxis> fingers;
    std::vector<double> values;
    std::string problem;
    double gap = 0;
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
      fingers.clear();
      values.clear();
      for (int i = 0; i < K; ++i) {
        const double L = detail::uniform(rng, g.lengthMin, g.lengthMax);
        const double rad = detail::uniform(rng, g.radiusMin, g.radiusMax);
        const double nominal = nominalAngle(i, K, g.spread);
        const double angle = detail::uniform(rng, nominal - g.angleRange, nominal + g.angleRange);
        const double curl = detail::uniform(rng, g.curlMin, g.curlMax);
        fingers.push_back(makeFinger(o, palm, i, L, rad, angle, curl));
        values.insert(values.end(), {L, rad, angle, curl});
      }
      problem = layoutProblem(fingers, palm, o.fingerMinGap, gap);
      if (problem.empty()) break;
      ++redrawn;
    }
    if (!problem.empty())
      throw InvalidArgument("shape " + r.name + ": no valid finger layout in " + std::to_string(kMaxAttempts) +
                            " draws (last: " + problem +
                            "); increase <finger_pitch> or <finger_spread>, or reduce <finger_angle_range>, "
                            "<finger_curl>, <finger_radius> or <finger_min_gap>");
    smallestGap = std::min(smallestGap, gap);
    if (K > 1) values.push_back(gap);
    r.values = values;
    build(fingers, r);
    c.shapes.push_back(std::move(r));
  }

  // ground truth: guides at fixed part-local parameters on every shape, counts from the reference
  // shape (group 0's mid-range lengths, radii and curls, nominal angles)
  ShapeRecord reference;
  {
    const GroupRanges g = rangesOf(o, 0);
    std::vector<FingerAxis> fingers;
    for (int i = 0; i < K; ++i)
      fingers.push_back(makeFinger(o, palm, i, 0.5 * (g.lengthMin + g.lengthMax), 0.5 * (g.radiusMin + g.radiusMax),
                                   nominalAngle(i, K, g.spread), 0.5 * (g.curlMin + g.curlMax)));
    build(fingers, reference);
  }
  const double scale = std::max(o.palmSize[0], o.palmSize[1]);
  const double maxMove = 2 * o.fingerBlend + 1e-6 * scale;
  std::vector<std::vector<Guide>> guides;
  if (flat) {
    const std::vector<int> counts = counts2D(static_cast<const FingeredPalm<2>&>(*reference.shape2), o.groundTruthPoints);
    for (const auto& r : c.shapes) guides.push_back(guides2D(*std::static_pointer_cast<const FingeredPalm<2>>(r.shape2), counts));
  } else {
    const Lattice3D L = lattice3D(static_cast<const FingeredPalm<3>&>(*reference.shape3), o.groundTruthPoints);
    for (const auto& r : c.shapes) guides.push_back(guides3D(*std::static_pointer_cast<const FingeredPalm<3>>(r.shape3), L));
  }
  const size_t m = guides.empty() ? 0 : guides.front().size();
  std::vector<std::vector<Vector3>> projected(c.shapes.size(), std::vector<Vector3>(m));
  std::vector<char> keep(m, 1);
  double largestMove = 0;
  for (size_t k = 0; k < c.shapes.size(); ++k)
    for (size_t i = 0; i < m; ++i) {
      const Guide& gd = guides[k][i];
      bool ok;
      if (flat) {
        Point<2> out;
        const auto& s = *std::static_pointer_cast<const FingeredPalm<2>>(c.shapes[k].shape2);
        ok = projectToSurface<2>(s, gd.point.head<2>(), gd.normal.head<2>(), maxMove, scale, out);
        projected[k][i] << out, 0;
      } else {
        Point<3> out;
        const auto& s = *std::static_pointer_cast<const FingeredPalm<3>>(c.shapes[k].shape3);
        ok = projectToSurface<3>(s, gd.point, gd.normal, maxMove, scale, out);
        projected[k][i] = out;
      }
      if (!ok && flat)
        throw InvalidArgument("shape " + c.shapes[k].name + ": ground-truth point " + std::to_string(i) +
                              " does not reach the outline within " + num(maxMove) +
                              " of its guide; reduce <ground_truth_points> or <finger_blend_radius>");
      if (!ok) keep[i] = 0;
    }
  // 3D: a guide inside another part (or too deep in a blend) on any shape is dropped from all
  size_t kept = 0;
  for (size_t i = 0; i < m; ++i) kept += keep[i] ? 1 : 0;
  if (o.groundTruthPoints > 0 && kept == 0)
    throw InvalidArgument("no ground-truth point lies on the outer surface of every shape");
  const int dim = flat ? 2 : 3;
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    PointMatrix& P = c.shapes[k].points;
    P.resize(static_cast<Eigen::Index>(kept), dim);
    Eigen::Index row = 0;
    for (size_t i = 0; i < m; ++i)
      if (keep[i]) {
        P.row(row++) = projected[k][i].head(dim).transpose();
        largestMove = std::max(largestMove, (projected[k][i] - guides[k][i].point).norm());
      }
  }
  c.summary.push_back({"finger_redraws", std::to_string(redrawn)});
  if (K > 1) c.summary.push_back({"smallest_gap", num(smallestGap)});
  c.summary.push_back({"ground_truth_candidates", std::to_string(m)});
  c.summary.push_back({"ground_truth_points", std::to_string(kept)});
  c.summary.push_back({"largest_projection", num(largestMove)});
}

}  // namespace pssm::generate
