#include "pssm/Generate/Cohort.h"

#include "FamilyInternal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Memory.h"
#include "pssm/IO/Parameters.h"

namespace pssm::generate {

namespace {

const std::pair<Family, const char*> kFamilies[] = {
    {Family::Sphere, "sphere"},         {Family::Ellipsoid, "ellipsoid"},     {Family::Torus, "torus"},
    {Family::LongitudinalTorus, "longitudinal_torus"}, {Family::BoxBump2D, "box_bump_2d"},
    {Family::BoxBump3D, "box_bump_3d"}, {Family::CoffeeBean, "coffee_bean"},
    {Family::Fingers2D, "fingers_2d"},  {Family::Fingers3D, "fingers_3d"}};

// One value for every axis or one per axis.
double perAxis(const std::vector<double>& v, int axis, double fallback) {
  if (v.empty()) return fallback;
  return v.size() == 1 ? v[0] : v[static_cast<size_t>(axis)];
}

template <unsigned D>
void boundsOf(const ImplicitShape<D>& s, int dim, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  const auto l = s.lower(), u = s.upper();
  for (int a = 0; a < dim; ++a) {
    lo[a] = l[a];
    hi[a] = u[a];
  }
}

void shapeBounds(const ShapeRecord& r, int dim, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  if (r.shape3) boundsOf(*r.shape3, dim, lo, hi);
  else boundsOf(*r.shape2, dim, lo, hi);
}

std::string formatBox(const std::array<double, 3>& lo, const std::array<double, 3>& hi, int dim) {
  std::ostringstream o;
  for (int a = 0; a < dim; ++a) o << (a ? " x " : "") << "[" << formatDouble(lo[a]) << ", " << formatDouble(hi[a]) << "]";
  return o.str();
}

Grid makeGrid(const GenerateOptions& o, const Cohort& c) {
  const int dim = c.dimension;
  Grid g;
  g.dimension = dim;
  std::array<double, 3> lo_{{0, 0, 0}}, hi_{{0, 0, 0}};  // the cohort's joint bounding box
  for (size_t k = 0; k < c.shapes.size(); ++k) {
    std::array<double, 3> l, h;
    shapeBounds(c.shapes[k], dim, l, h);
    for (int a = 0; a < dim; ++a) {
      lo_[a] = k ? std::min(lo_[a], l[a]) : l[a];
      hi_[a] = k ? std::max(hi_[a], h[a]) : h[a];
    }
  }
  // The grid's size from <spacing> (and <padding>) when <size> is empty: checked as a double
  // first, so a tiny spacing is refused with the size it asks for instead of overflowing.
  double voxels = 1;
  std::string dims;
  for (int a = 0; a < dim; ++a) {
    const double sp = perAxis(o.spacing, a, 1.0), c = perAxis(o.center, a, 0.0);
    double n = 0;
    if (!o.size.empty()) n = o.size.size() == 1 ? o.size[0] : o.size[static_cast<size_t>(a)];
    else if (o.origin.empty()) n = std::ceil((hi_[a] - c) / sp) - std::floor((lo_[a] - c) / sp) + 2 + 2.0 * o.padding;
    else n = std::ceil((hi_[a] - perAxis(o.origin, a, 0)) / sp) + 1 + o.padding;
    n = std::max(n, 2.0);
    if (n > double(std::numeric_limits<int>::max()))
      throw InvalidArgument(std::string(o.size.empty() ? "tag <spacing>" : "tag <size>") + ": the image grid would have " +
                            formatDouble(n) + " voxels along axis " + std::to_string(a) + ", more than an image can hold");
    voxels *= n;
    dims += (a ? "x" : "") + formatDouble(n);
  }
  const std::string tag = o.size.empty() ? "tag <spacing>" : "tag <size>";
  // per shape at once: the voxel values (float), their ITK image (float) and, for a surface,
  // VTK's copy of the field (float)
  ensureMemoryFits(voxels * 3 * sizeof(float), tag + ": an image grid of " + dims + " voxels");
  for (int a = 0; a < dim; ++a) {
    const double sp = perAxis(o.spacing, a, 1.0), c = perAxis(o.center, a, 0.0);
    g.spacing[a] = sp;
    if (o.size.empty() && o.origin.empty()) {
      // Automatic grid: voxel corners on the lattice c + k sp, so faces of boxes whose half
      // extents are multiples of the spacing fall between voxel centres; one spare cell plus
      // <padding> voxels on each side of the cohort's bounding box.
      const long lo = static_cast<long>(std::floor((lo_[a] - c) / sp)) - 1 - o.padding;
      const long hi = static_cast<long>(std::ceil((hi_[a] - c) / sp)) + 1 + o.padding;
      g.size[a] = static_cast<int>(hi - lo);
      g.origin[a] = c + (lo + 0.5) * sp;
    } else if (o.size.empty()) {
      g.origin[a] = perAxis(o.origin, a, 0);
      g.size[a] = static_cast<int>(std::ceil((hi_[a] - g.origin[a]) / sp)) + 1 + o.padding;
    } else {
      g.size[a] = o.size.size() == 1 ? o.size[0] : o.size[static_cast<size_t>(a)];
      // a given size without origin is centred on <center>
      g.origin[a] = o.origin.empty() ? c - 0.5 * (g.size[a] - 1) * sp : perAxis(o.origin, a, 0);
    }
    if (g.size[a] < 2) g.size[a] = 2;
  }
  // every shape must lie strictly inside the grid, so its boundary is a 0/1 transition
  for (const auto& r : c.shapes) {
    std::array<double, 3> l, h, gl, gh;
    shapeBounds(r, dim, l, h);
    bool fits = true;
    for (int a = 0; a < dim; ++a) {
      gl[a] = g.origin[a];
      gh[a] = g.origin[a] + (g.size[a] - 1) * g.spacing[a];
      fits = fits && l[a] > gl[a] && h[a] < gh[a];
    }
    if (!fits)
      throw InvalidArgument("shape " + r.name + " occupies " + formatBox(l, h, dim) +
                            " but the image grid covers only " + formatBox(gl, gh, dim) +
                            "; enlarge <size>, change <origin>/<spacing>, or leave <size> empty for automatic");
  }
  return g;
}

}  // namespace

const char* familyName(Family f) {
  for (const auto& p : kFamilies)
    if (p.first == f) return p.second;
  return "?";
}

bool familyFromName(const std::string& name, Family& out) {
  for (const auto& p : kFamilies)
    if (name == p.second) {
      out = p.first;
      return true;
    }
  return false;
}

std::string familyNames() {
  std::string s;
  for (const auto& p : kFamilies) s += (s.empty() ? "" : ", ") + std::string(p.second);
  return s;
}

std::size_t Grid::voxelCount() const {
  std::size_t n = 1;
  for (int a = 0; a < dimension; ++a) n *= static_cast<std::size_t>(size[a]);
  return n;
}

std::string shapeName(const std::string& prefix, int k, int n) {
  const int width = std::max(3, static_cast<int>(std::to_string(std::max(0, n - 1)).size()));
  std::string num = std::to_string(k);
  return prefix + "_" + std::string(static_cast<size_t>(std::max(0, width - static_cast<int>(num.size()))), '0') + num;
}

Cohort drawCohort(const GenerateOptions& o) {
  Cohort c;
  c.family = o.family;
  c.dimension = familyDimension(o.family);
  Random rng(o.seed);
  switch (o.family) {
    case Family::Sphere:
    case Family::Ellipsoid: drawSpheresOrEllipsoids(o, rng, c); break;
    case Family::Torus: drawTori(o, rng, c); break;
    case Family::LongitudinalTorus: drawLongitudinalTori(o, rng, c); break;
    case Family::BoxBump2D:
    case Family::BoxBump3D: drawBoxBumps(o, rng, c); break;
    case Family::CoffeeBean: drawCoffeeBeans(o, rng, c); break;
    case Family::Fingers2D:
    case Family::Fingers3D: drawFingers(o, rng, c); break;
  }
  if (c.shapes.empty()) throw InvalidArgument("the cohort has no shapes");
  c.grid = makeGrid(o, c);
  return c;
}

}  // namespace pssm::generate
