// align (ICP to the cohort medoid or a named subject) and surface (mesh output).
#include <Eigen/LU>

#include <algorithm>
#include <limits>
#include <map>

#include "Steps.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Common/Threads.h"
#include "pssm/Groom/Outline.h"
#include "pssm/Groom/Surface.h"
#include "pssm/Image/Geometry.h"

namespace pssm::groom {

static TriangleMesh shapeSurface(const SubjectState& s, double isovalue) {
  auto ls = insideLevelSet<3>(s);
  return extractSurface(ls.GetPointer(), s.kind == ImageKind::Binary ? 0.0 : isovalue);
}
static Outline shapeOutline(const SubjectState& s, double isovalue) {
  auto ls = insideLevelSet<2>(s);
  return extractOutline(ls.GetPointer(), s.kind == ImageKind::Binary ? 0.0 : isovalue);
}
/// Outline points in the z = 0 plane, as a mesh without faces.
static TriangleMesh planarPoints(const Outline& o) {
  TriangleMesh m;
  m.V.setZero(o.numPoints(), 3);
  m.V.leftCols<2>() = o.V;
  return m;
}

const ParameterTable& alignTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_align",
                     "Aligns every subject to a reference: centroids first, then ICP "
                     "(vtkIterativeClosestPointTransform) between the extracted, decimated surfaces; in 2D ICP "
                     "with the closed-form 2D rotation (and scale) between outlines resampled to surface_vertices "
                     "points (never a mirror). The reference "
                     "is the cohort medoid (smallest summed centred Chamfer distance to the others) or a named "
                     "subject. The transform is applied to the image (resampled on its own grid) or only written.");
    t.add("method", ParamType::String, "rigid", "rigid or similarity.");
    t.add("reference", ParamType::String, "", "Name of the reference subject; empty = the cohort medoid.");
    t.add("iterations", ParamType::Int, "50", "Maximum ICP iterations.").range(1, 100000);
    t.add("landmarks", ParamType::Int, "1000", "ICP landmarks (points of the source used per iteration).")
        .range(3, 10000000);
    t.add("surface_vertices", ParamType::Int, "2000",
          "Surfaces are decimated (2D outlines resampled) to about this many vertices.")
        .range(100, 10000000);
    t.add("apply", ParamType::Bool, "true",
          "Resample the image into the aligned pose; false writes <output>.alignment.txt instead.");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const std::string m = p.getString("method");
      if (m != "rigid" && m != "similarity")
        issues.push_back(p.issue("method", "<method> must be rigid or similarity, got '" + m + "'"));
    });
    return t;
  }();
  return t;
}

namespace {
class AlignStep : public StepIn2DAnd3D<AlignStep> {
public:
  explicit AlignStep(const Parameters& p)
      : similarity_(p.getString("method") == "similarity"), reference_(p.getString("reference")),
        iterations_(p.getInt("iterations")), landmarks_(p.getInt("landmarks")),
        vertices_(p.getInt("surface_vertices")), apply_(p.getBool("apply")) {}
  std::string name() const override { return "align"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  bool needsCohort() const override { return true; }
  void checkSubjects(const std::vector<std::string>& names) const override {
    if (!reference_.empty() && std::find(names.begin(), names.end(), reference_) == names.end())
      throw InvalidArgument("align: reference subject '" + reference_ + "' is not in the cohort");
  }
  template <unsigned D>
  CohortSummary summarizeIn(const SubjectState& s) const {
    CohortSummary out;
    if constexpr (D == 2) out.outline = resampleOutline(shapeOutline(s, 0.0), vertices_);
    else out.mesh = decimateSurface(shapeSurface(s, 0.0), vertices_);
    return out;
  }
  void prepare(const std::vector<CohortSummary>& sums, const std::vector<std::string>& names) override {
    const long n = long(sums.size());
    if (n == 0) return;
    long ref = -1;
    if (!reference_.empty()) {
      for (long i = 0; i < n; ++i)
        if (names[i] == reference_) ref = i;
      if (ref < 0) throw InvalidArgument("align: reference subject '" + reference_ + "' is not in the cohort");
    } else {
      std::vector<TriangleMesh> points;  // the medoid of 2D outlines from their points (z = 0)
      for (const auto& s : sums)
        if (s.dimension == 2) points.push_back(planarPoints(s.outline));
      auto meshes = [&](long i) -> const TriangleMesh& {
        return points.empty() ? sums[std::size_t(i)].mesh : points[std::size_t(i)];
      };
      std::vector<double> dist(std::size_t(n * n), 0.0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threadCount())
      for (long k = 0; k < n * n; ++k) {
        const long i = k / n, j = k % n;
        if (i < j) dist[std::size_t(k)] = centredChamferDistance(meshes(i), meshes(j));
      }
      double best = std::numeric_limits<double>::infinity();
      for (long i = 0; i < n; ++i) {
        double sum = 0;
        for (long j = 0; j < n; ++j) sum += dist[std::size_t(std::min(i, j) * n + std::max(i, j))];
        if (sum < best) {
          best = sum;
          ref = i;
        }
      }
    }
    log::info("align: reference subject " + names[ref]);
    std::vector<Matrix4> M(std::size_t(n), Matrix4::Identity());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threadCount())
    for (long i = 0; i < n; ++i)
      if (i != ref)
        M[std::size_t(i)] = sums[std::size_t(i)].dimension == 2
                                ? icpTransform2D(sums[i].outline, sums[ref].outline, similarity_, iterations_, landmarks_)
                                : icpTransform(sums[i].mesh, sums[ref].mesh, similarity_, iterations_, landmarks_);
    transforms_.clear();
    for (long i = 0; i < n; ++i) transforms_[names[i]] = M[std::size_t(i)];
    referenceName_ = names[ref];
  }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    auto it = transforms_.find(s.name);
    if (it == transforms_.end()) throw InvalidArgument("align: no transform was computed for this subject");
    const Matrix4& M = it->second;  // current groomed space -> aligned space
    if (!apply_) {
      s.alignment = M;
      s.hasAlignment = true;
      return;
    }
    const Matrix4 inv = M.inverse();
    std::array<double, 16> a{};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) a[std::size_t(r * 4 + c)] = inv(r, c);
    typename FloatImage<D>::Pointer& image = s.imageOf<D>();
    const ImageGrid<D> grid = gridOf<D>(image.GetPointer());
    auto moved = resampleAffine<D>(image.GetPointer(), grid, a, s.kind != ImageKind::Binary, 0.0f);
    if (s.kind == ImageKind::Binary) {
      float* buf = moved->GetBufferPointer();
      const std::size_t n = moved->GetLargestPossibleRegion().GetNumberOfPixels();
      for (std::size_t i = 0; i < n; ++i) buf[i] = buf[i] >= 0.5f ? 1.0f : 0.0f;
    }
    image = moved;
    s.toOriginal = s.toOriginal * inv;
  }

private:
  bool similarity_;
  std::string reference_;
  int iterations_, landmarks_, vertices_;
  bool apply_;
  std::map<std::string, Matrix4> transforms_;
  std::string referenceName_;
};
}  // namespace
std::unique_ptr<Step> make_align(const Parameters& p) { return std::make_unique<AlignStep>(p); }

// ---- surface -------------------------------------------------------------------------------------
const ParameterTable& surfaceTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_surface",
                     "Extracts the surface (vtkFlyingEdges3D marching cubes) at isovalue in physical coordinates of "
                     "the groomed space, optionally smooths it (windowed sinc) and decimates it (quadric) to a "
                     "target vertex count, and writes it beside the distance transform. Must be the last step. "
                     "2D images: the outline (marching squares), closed polylines with the interior on their left, "
                     "smoothed the same way and resampled at equal arc-length steps to target_vertices points; "
                     "written as vtk or vtp polydata with lines.");
    t.add("isovalue", ParamType::Double, "0", "Level taken as the surface (binaries: always midway, 0.5).");
    t.add("smoothing_iterations", ParamType::Int, "0", "Windowed-sinc iterations (0 = no smoothing).").range(0, 10000);
    t.add("passband", ParamType::Double, "0.1", "Windowed-sinc pass band (smaller = smoother).").range(1e-6, 2);
    t.add("target_vertices", ParamType::Int, "0", "Decimate to about this many vertices (0 = keep all).")
        .range(0, 100000000);
    t.add("format", ParamType::String, "vtk", "Mesh file format: vtk, vtp, ply, stl, obj or off.");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const std::string f = p.getString("format");
      if (f != "vtk" && f != "vtp" && f != "ply" && f != "stl" && f != "obj" && f != "off")
        issues.push_back(p.issue("format", "<format> must be one of vtk vtp ply stl obj off, got '" + f + "'"));
    });
    return t;
  }();
  return t;
}
namespace {
class SurfaceStep : public StepIn2DAnd3D<SurfaceStep> {
public:
  explicit SurfaceStep(const Parameters& p)
      : isovalue_(p.getDouble("isovalue")), smooth_(p.getInt("smoothing_iterations")),
        passband_(p.getDouble("passband")), target_(p.getInt("target_vertices")), ext_("." + p.getString("format")) {}
  std::string name() const override { return "surface"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  std::string refuses(unsigned dimension) const override {
    if (dimension == 3 || ext_ == ".vtk" || ext_ == ".vtp") return {};
    return "format '" + ext_.substr(1) + "' holds triangles only and cannot hold a 2D outline (polylines); use vtk or vtp";
  }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    if constexpr (D == 2) {
      s.outline = resampleOutline(smoothOutline(shapeOutline(s, isovalue_), smooth_, passband_), target_);
      s.hasOutline = true;
    } else {
      s.mesh = decimateSurface(smoothSurface(shapeSurface(s, isovalue_), smooth_, passband_), target_);
      s.hasMesh = true;
    }
    s.meshExtension = ext_;
  }

private:
  double isovalue_;
  int smooth_;
  double passband_;
  int target_;
  std::string ext_;
};
}  // namespace
std::unique_ptr<Step> make_surface(const Parameters& p) { return std::make_unique<SurfaceStep>(p); }

}  // namespace pssm::groom
