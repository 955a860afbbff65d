#include "pssm/Groom/Outline.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <unordered_map>

#include "PolyDataFilters.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/IO/VtkMesh.h"

namespace pssm::groom {

namespace {
struct LoopBuilder {
  std::vector<double> x, y;  // points in index coordinates
  std::vector<int> next;
  std::unordered_map<long long, int> ids;  // grid edge -> point
};
}  // namespace

Outline extractOutline(const FloatImage2* image, double iso) {
  const auto region = image->GetLargestPossibleRegion();
  const long nx = long(region.GetSize(0)), ny = long(region.GetSize(1));
  const float* buf = image->GetBufferPointer();
  // Values on the grid with a virtual ring of outside around it (i in [-1, nx], j in [-1, ny]):
  // the ring repeats the nearest pixel, mirrored about the isovalue when that pixel is inside, so
  // a crossing towards the ring lies half a pixel beyond the border.
  auto value = [&](long i, long j) -> double {
    if (i >= 0 && i < nx && j >= 0 && j < ny) return buf[j * nx + i];
    const double v = buf[std::clamp(j, 0L, ny - 1) * nx + std::clamp(i, 0L, nx - 1)];
    return v < iso ? 2 * iso - v : v;
  };
  const long px = nx + 2;
  LoopBuilder b;
  // point on the edge from grid point (i, j) along axis (0: +x, 1: +y)
  auto point = [&](long i, long j, int axis) {
    const long long key = 2LL * ((j + 1) * px + (i + 1)) + axis;
    auto it = b.ids.find(key);
    if (it != b.ids.end()) return it->second;
    const double f0 = value(i, j), f1 = axis == 0 ? value(i + 1, j) : value(i, j + 1);
    const double t = (iso - f0) / (f1 - f0);
    const int id = int(b.x.size());
    b.x.push_back(double(i) + (axis == 0 ? t : 0.0));
    b.y.push_back(double(j) + (axis == 1 ? t : 0.0));
    b.next.push_back(-1);
    b.ids.emplace(key, id);
    return id;
  };
  for (long j = -1; j < ny; ++j)
    for (long i = -1; i < nx; ++i) {
      // corners counter-clockwise: (i,j) (i+1,j) (i+1,j+1) (i,j+1)
      const double c[4] = {value(i, j), value(i + 1, j), value(i + 1, j + 1), value(i, j + 1)};
      bool in[4];
      int count = 0;
      for (int k = 0; k < 4; ++k) count += (in[k] = c[k] < iso);
      if (count == 0 || count == 4) continue;
      // crossings in counter-clockwise order along the cell's edges; an exit leaves the interior
      int pt[4], kind[4];  // kind: 1 exit, 0 entry, -1 none
      for (int k = 0; k < 4; ++k) {
        kind[k] = -1;
        if (in[k] == in[(k + 1) % 4]) continue;
        kind[k] = in[k] ? 1 : 0;
        pt[k] = k == 0 ? point(i, j, 0) : k == 1 ? point(i + 1, j, 1) : k == 2 ? point(i, j + 1, 0) : point(i, j, 1);
      }
      // an exit joins the next entry counter-clockwise when the cell's centre is inside (the two
      // inside corners of a saddle connect), else the previous one; both agree without a saddle
      const bool centreInside = 0.25 * (c[0] + c[1] + c[2] + c[3]) < iso;
      for (int k = 0; k < 4; ++k) {
        if (kind[k] != 1) continue;
        for (int s = 1; s < 4; ++s) {
          const int e = centreInside ? (k + s) % 4 : (k + 4 - s) % 4;
          if (kind[e] == 0) {
            b.next[std::size_t(pt[k])] = pt[e];
            break;
          }
        }
      }
    }
  if (b.x.empty())
    throw InvalidArgument("the image has no outline at isovalue " + std::to_string(iso));

  // Index -> physical: x = origin + direction * spacing .* (index + region start).
  const auto origin = image->GetOrigin();
  const auto sp = image->GetSpacing();
  const auto dir = image->GetDirection();
  const double start[2] = {double(region.GetIndex(0)), double(region.GetIndex(1))};
  const bool mirrored = dir(0, 0) * dir(1, 1) - dir(0, 1) * dir(1, 0) < 0;
  Outline out;
  std::vector<double> px2, py2;
  std::vector<char> seen(b.x.size(), 0);
  for (std::size_t first = 0; first < b.x.size(); ++first) {
    if (seen[first]) continue;
    std::vector<int> loop;
    for (int p = int(first); !seen[std::size_t(p)]; p = b.next[std::size_t(p)]) {
      if (p < 0) throw NumericalError("outline: a contour does not close (marching squares)");
      seen[std::size_t(p)] = 1;
      loop.push_back(p);
    }
    if (mirrored) std::reverse(loop.begin(), loop.end());
    std::vector<int> kept;
    for (int p : loop) {
      const double u = b.x[std::size_t(p)] + start[0], v = b.y[std::size_t(p)] + start[1];
      const double X = origin[0] + dir(0, 0) * sp[0] * u + dir(0, 1) * sp[1] * v;
      const double Y = origin[1] + dir(1, 0) * sp[0] * u + dir(1, 1) * sp[1] * v;
      // a pixel exactly at the isovalue makes neighbouring edges share a point: keep it once
      if (!kept.empty() && X == px2.back() && Y == py2.back()) continue;
      px2.push_back(X);
      py2.push_back(Y);
      kept.push_back(int(px2.size()) - 1);
    }
    while (kept.size() > 1 && px2[std::size_t(kept.back())] == px2[std::size_t(kept.front())] &&
           py2[std::size_t(kept.back())] == py2[std::size_t(kept.front())])
      kept.pop_back();
    if (kept.size() >= 3) out.loops.push_back(std::move(kept));
  }
  out.V.resize(Eigen::Index(px2.size()), 2);
  for (std::size_t i = 0; i < px2.size(); ++i) out.V.row(Eigen::Index(i)) << px2[i], py2[i];
  if (out.loops.empty()) throw InvalidArgument("the image has no outline at isovalue " + std::to_string(iso));
  return out;
}

double outlineLength(const Outline& o) {
  double len = 0;
  for (const auto& loop : o.loops)
    for (std::size_t k = 0; k < loop.size(); ++k)
      len += (o.V.row(loop[(k + 1) % loop.size()]) - o.V.row(loop[k])).norm();
  return len;
}

double enclosedArea(const Outline& o) {
  double a = 0;
  for (const auto& loop : o.loops)
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const auto p = o.V.row(loop[k]), q = o.V.row(loop[(k + 1) % loop.size()]);
      a += 0.5 * (p[0] * q[1] - p[1] * q[0]);
    }
  return a;
}

Outline resampleOutline(const Outline& o, int target) {
  if (target <= 0 || o.numPoints() <= target) return o;
  const double total = outlineLength(o);
  Outline out;
  std::vector<double> xs, ys;
  for (const auto& loop : o.loops) {
    const std::size_t m = loop.size();
    std::vector<double> cum(m + 1, 0.0);
    for (std::size_t k = 0; k < m; ++k) cum[k + 1] = cum[k] + (o.V.row(loop[(k + 1) % m]) - o.V.row(loop[k])).norm();
    const double len = cum[m];
    const int n = std::max(3, int(std::lround(double(target) * len / total)));
    std::vector<int> ids;
    std::size_t seg = 0;
    for (int q = 0; q < n; ++q) {
      const double s = len * double(q) / double(n);
      while (seg + 1 < m && cum[seg + 1] <= s) ++seg;
      const double l = cum[seg + 1] - cum[seg];
      const double t = l > 0 ? (s - cum[seg]) / l : 0.0;
      const auto p = o.V.row(loop[seg]), r = o.V.row(loop[(seg + 1) % m]);
      xs.push_back(p[0] + t * (r[0] - p[0]));
      ys.push_back(p[1] + t * (r[1] - p[1]));
      ids.push_back(int(xs.size()) - 1);
    }
    out.loops.push_back(std::move(ids));
  }
  out.V.resize(Eigen::Index(xs.size()), 2);
  for (std::size_t i = 0; i < xs.size(); ++i) out.V.row(Eigen::Index(i)) << xs[i], ys[i];
  return out;
}

namespace {
vtkSmartPointer<vtkPolyData> toPolyData(const Outline& o) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (int i = 0; i < o.numPoints(); ++i) pts->InsertNextPoint(o.V(i, 0), o.V(i, 1), 0.0);
  vtkNew<vtkCellArray> lines;
  for (const auto& loop : o.loops) {
    lines->InsertNextCell(vtkIdType(loop.size() + 1));
    for (int p : loop) lines->InsertCellPoint(p);
    lines->InsertCellPoint(loop.front());
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetLines(lines);
  return pd;
}

/// Loops of the closed polylines of `pd`; `what` names the source in messages.
Outline fromPolyData(vtkPolyData* pd, const std::string& what) {
  Outline o;
  if (!pd || pd->GetNumberOfLines() == 0) throw InvalidArgument(what + ": no polylines");
  o.V.resize(pd->GetNumberOfPoints(), 2);
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double p[3];
    pd->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) throw InvalidArgument(what + ": non-finite point coordinates");
    o.V.row(i) << p[0], p[1];
  }
  vtkNew<vtkIdList> ids;
  vtkCellArray* lines = pd->GetLines();
  int k = 0;
  for (lines->InitTraversal(); lines->GetNextCell(ids); ++k) {
    const vtkIdType n = ids->GetNumberOfIds();
    if (n < 4 || ids->GetId(0) != ids->GetId(n - 1))
      throw InvalidArgument(what + ": polyline " + std::to_string(k) + " is not a closed loop");
    std::vector<int> loop;
    for (vtkIdType j = 0; j + 1 < n; ++j) loop.push_back(int(ids->GetId(j)));
    o.loops.push_back(std::move(loop));
  }
  return o;
}

std::string lowerExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}
}  // namespace

Outline smoothOutline(const Outline& o, int iterations, double passband) {
  if (iterations <= 0) return o;
  return fromPolyData(windowedSincSmoothing(toPolyData(o), iterations, passband), "smoothed outline");
}

void writeOutline(const std::string& path, const Outline& o) {
  const std::string ext = lowerExtension(path);
  if (ext != ".vtk" && ext != ".vtp")
    throw IOError(path + ": an outline is written as .vtk or .vtp polydata, not '" + ext + "'");
  writeVtkPolyData(path, toPolyData(o));
}

Outline readOutline(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IOError(path + ": outline file does not exist");
  const std::string ext = lowerExtension(path);
  if (ext != ".vtk" && ext != ".vtp")
    throw IOError(path + ": unknown outline format '" + ext + "' (supported: .vtk .vtp)");
  return fromPolyData(readVtkPolyData(path), path);
}

Matrix4 icpTransform2D(const Outline& sourceOutline, const Outline& targetOutline, bool similarity, int iterations,
                       int landmarks) {
  const Points2& source = sourceOutline.V;
  const Points2& target = targetOutline.V;
  const Eigen::Index n = source.rows(), m = target.rows();
  if (n < 2 || m < 2) throw InvalidArgument("icp: too few points");
  const Eigen::Index L = std::min<Eigen::Index>(n, std::max(2, landmarks));
  Points2 src(L, 2);
  for (Eigen::Index k = 0; k < L; ++k) src.row(k) = source.row(k * n / L);
  // neighbours of each target point along its loop
  std::vector<std::array<int, 2>> around(std::size_t(m), {-1, -1});
  for (const auto& loop : targetOutline.loops)
    for (std::size_t k = 0; k < loop.size(); ++k)
      around[std::size_t(loop[k])] = {loop[(k + loop.size() - 1) % loop.size()], loop[(k + 1) % loop.size()]};
  vtkNew<vtkPoints> tp;
  tp->SetDataTypeToDouble();
  for (Eigen::Index i = 0; i < m; ++i) tp->InsertNextPoint(target(i, 0), target(i, 1), 0.0);
  vtkNew<vtkPolyData> tpd;
  tpd->SetPoints(tp);
  vtkNew<vtkStaticPointLocator> loc;
  loc->SetDataSet(tpd);
  loc->BuildLocator();
  // closest point on the two segments at the nearest target vertex
  auto closest = [&](const Eigen::RowVector2d& x) {
    const double p[3] = {x[0], x[1], 0.0};
    const vtkIdType j = loc->FindClosestPoint(p);
    Eigen::RowVector2d best = target.row(j);
    double bestD = (x - best).squaredNorm();
    for (int other : around[std::size_t(j)]) {
      if (other < 0) continue;
      const Eigen::RowVector2d a = target.row(j), e = target.row(other) - a;
      const double l2 = e.squaredNorm();
      if (!(l2 > 0)) continue;
      const Eigen::RowVector2d q = a + std::clamp((x - a).dot(e) / l2, 0.0, 1.0) * e;
      const double d = (x - q).squaredNorm();
      if (d < bestD) {
        bestD = d;
        best = q;
      }
    }
    return best;
  };

  // current map x -> s R x + t, started by matching the centroids of all points
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  Eigen::Vector2d t = (target.colwise().mean() - source.colwise().mean()).transpose();
  Points2 moved = (src * A.transpose()).rowwise() + t.transpose(), matched(L, 2);
  for (int it = 0; it < iterations; ++it) {
    for (Eigen::Index k = 0; k < L; ++k) matched.row(k) = closest(moved.row(k));
    // closed-form best rotation (and scale) taking src onto matched
    const Eigen::RowVector2d ca = src.colwise().mean(), cb = matched.colwise().mean();
    double sxx = 0, sxy = 0, saa = 0;
    for (Eigen::Index k = 0; k < L; ++k) {
      const Eigen::RowVector2d a = src.row(k) - ca, b = matched.row(k) - cb;
      sxx += a[0] * b[0] + a[1] * b[1];
      sxy += a[0] * b[1] - a[1] * b[0];
      saa += a.squaredNorm();
    }
    const double theta = std::atan2(sxy, sxx);
    const double scale = similarity && saa > 0 ? std::hypot(sxx, sxy) / saa : 1.0;
    A << scale * std::cos(theta), -scale * std::sin(theta), scale * std::sin(theta), scale * std::cos(theta);
    t = cb.transpose() - A * ca.transpose();
    const Points2 next = (src * A.transpose()).rowwise() + t.transpose();
    const double meanMove = (next - moved).rowwise().norm().mean();
    moved = next;
    if (meanMove < 1e-6) break;
  }
  Matrix4 M = Matrix4::Identity();
  M.block<2, 2>(0, 0) = A;
  M(0, 3) = t[0];
  M(1, 3) = t[1];
  return M;
}

}  // namespace pssm::groom
