// Steps that change the grid or the position: resample, center, crop.
#include <algorithm>
#include <cmath>
#include <limits>

#include "Steps.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Memory.h"
#include "pssm/IO/Parameters.h"
#include "pssm/Image/Geometry.h"
#include "pssm/Image/LevelSet.h"

namespace pssm::groom {

// ---- resample ------------------------------------------------------------------------------------
const ParameterTable& resampleTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_resample",
                     "Isotropic resampling onto an identity-direction grid whose lattice passes through the physical "
                     "origin and which covers the input. Binaries are resampled binary-aware: antialias, resample "
                     "the level set linearly, threshold at zero. Level sets and distances are resampled linearly.");
    t.add("spacing", ParamType::Double, "0", "Output spacing (physical units); 0 = the finest spacing of the cohort.")
        .range(0, 1e6);
    t.add("max_spacing", ParamType::Double, "0", "With spacing 0: never coarser than this (0 = no cap).").range(0, 1e6);
    t.add("antialias_iterations", ParamType::Int, "20", "Antialias iterations before resampling a binary.")
        .range(1, 100000);
    t.add("antialias_max_rms", ParamType::Double, "0.01", "Antialias RMS stopping value before resampling a binary.")
        .range(0, 1);
    return t;
  }();
  return t;
}
namespace {
class ResampleStep : public StepIn2DAnd3D<ResampleStep> {
public:
  explicit ResampleStep(const Parameters& p)
      : spacing_(p.getDouble("spacing")), cap_(p.getDouble("max_spacing")),
        iterations_(p.getInt("antialias_iterations")), rms_(p.getDouble("antialias_max_rms")) {}
  std::string name() const override { return "resample"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  bool needsCohort() const override { return spacing_ == 0; }
  template <unsigned D>
  CohortSummary summarizeIn(const SubjectState& s) const {
    CohortSummary out;
    out.numbers = {minSpacing<D>(s.imageOf<D>().GetPointer())};
    return out;
  }
  void prepare(const std::vector<CohortSummary>& summaries, const std::vector<std::string>&) override {
    double finest = std::numeric_limits<double>::infinity();
    for (const auto& s : summaries) finest = std::min(finest, s.numbers.at(0));
    if (cap_ > 0) finest = std::min(finest, cap_);
    chosen_ = finest;
  }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    const double sp = spacing_ > 0 ? spacing_ : chosen_;
    if (!(sp > 0)) throw InvalidArgument("resample: the cohort spacing was not determined");
    typename FloatImage<D>::Pointer& image = s.imageOf<D>();
    const ImageGrid<D> in = gridOf<D>(image.GetPointer());
    const ImageGrid<D> out = isotropicCoveringGrid<D>(in, sp);
    if (out == in) return;
    // the resampled level set and the image it becomes (floats), before ITK allocates them
    double voxels = 1;
    std::string dims;
    for (unsigned d = 0; d < D; ++d) {
      voxels *= double(out.size[d]);
      dims += (d ? "x" : "") + std::to_string(out.size[d]);
    }
    ensureMemoryFits(voxels * 2 * sizeof(float),
                     "step <resample>: spacing " + formatDouble(sp) + " gives a grid of " + dims + " voxels");
    if (s.kind == ImageKind::Binary)
      image = resampleBinary<D>(image.GetPointer(), out, iterations_, rms_);
    else
      image = resample<D>(image.GetPointer(), out, Interpolation::Linear, true);
  }

private:
  double spacing_, cap_;
  int iterations_;
  double rms_;
  double chosen_ = 0;
};
}  // namespace
std::unique_ptr<Step> make_resample(const Parameters& p) { return std::make_unique<ResampleStep>(p); }

// ---- center --------------------------------------------------------------------------------------
const ParameterTable& centerTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_center",
                     "Translates the shape so its centre lies at the physical origin, by changing the image origin "
                     "only (no resampling, exact). The translation enters the subject's transform.");
    t.add("method", ParamType::String, "com", "com: centre of mass of the interior voxels; bbox: bounding-box centre.");
    t.add("snap_to_grid", ParamType::Bool, "true",
          "Round the translation so the voxel lattice keeps passing through the origin (the centre then lies "
          "within half a voxel of it); keeps subjects on one lattice so crop needs no interpolation.");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const std::string m = p.getString("method");
      if (m != "com" && m != "bbox") issues.push_back(p.issue("method", "<method> must be com or bbox, got '" + m + "'"));
    });
    return t;
  }();
  return t;
}
namespace {
class CenterStep : public StepIn2DAnd3D<CenterStep> {
public:
  explicit CenterStep(const Parameters& p) : bbox_(p.getString("method") == "bbox"), snap_(p.getBool("snap_to_grid")) {}
  std::string name() const override { return "center"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    auto ls = insideLevelSet<D>(s);
    PhysVec<D> c{}, lo{}, hi{};
    bool ok = false;
    if (bbox_) {
      ok = boundingBoxBelow<D>(ls.GetPointer(), 0.0f, lo, hi);
      for (unsigned d = 0; d < D; ++d) c[d] = 0.5 * (lo[d] + hi[d]);
    } else {
      ok = centerOfMassBelow<D>(ls.GetPointer(), 0.0f, c);
    }
    if (!ok) throw InvalidArgument("center: the shape is empty");
    FloatImage<D>* image = s.imageOf<D>().GetPointer();
    const ImageGrid<D> g = gridOf<D>(image);
    if (snap_ && g.identityDirection())
      for (unsigned d = 0; d < D; ++d) c[d] = g.origin[d] - g.spacing[d] * std::round((g.origin[d] - c[d]) / g.spacing[d]);
    auto origin = image->GetOrigin();
    for (unsigned d = 0; d < D; ++d) origin[d] -= c[d];
    image->SetOrigin(origin);
    s.toOriginal = s.toOriginal * translation(c[0], c[1], D == 3 ? c[D - 1] : 0.0);
  }

private:
  bool bbox_, snap_;
};
}  // namespace
std::unique_ptr<Step> make_center(const Parameters& p) { return std::make_unique<CenterStep>(p); }

// ---- crop ----------------------------------------------------------------------------------------
const ParameterTable& cropTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_crop",
                     "Crops (or pads) every subject to one common grid: the union of the shapes' bounding boxes plus "
                     "pad voxels, on the subjects' shared lattice. Every output then has the same size, origin, "
                     "spacing and direction. Subjects must share spacing, identity direction and lattice (resample "
                     "and center first); the copy is then exact.");
    t.add("pad", ParamType::Int, "0", "Voxels added around the common box.").range(0, 10000);
    return t;
  }();
  return t;
}
namespace {
class CropStep : public StepIn2DAnd3D<CropStep> {
public:
  explicit CropStep(const Parameters& p) : pad_(p.getInt("pad")) {}
  std::string name() const override { return "crop"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  bool needsCohort() const override { return true; }
  /// numbers: box lo (D), box hi (D), origin (D), spacing (D), identity direction (1 or 0)
  template <unsigned D>
  CohortSummary summarizeIn(const SubjectState& s) const {
    auto ls = insideLevelSet<D>(s);
    PhysVec<D> lo{}, hi{};
    if (!boundingBoxBelow<D>(ls.GetPointer(), 0.0f, lo, hi)) throw InvalidArgument("crop: the shape is empty");
    const ImageGrid<D> g = gridOf<D>(s.imageOf<D>().GetPointer());
    CohortSummary out;
    for (const PhysVec<D>* v : std::initializer_list<const PhysVec<D>*>{&lo, &hi, &g.origin, &g.spacing}) out.numbers.insert(out.numbers.end(), v->begin(), v->end());
    out.numbers.push_back(g.identityDirection() ? 1.0 : 0.0);
    return out;
  }
  void prepare(const std::vector<CohortSummary>& sums, const std::vector<std::string>& names) override {
    if (sums.empty()) return;
    if (sums[0].dimension == 2) prepareIn<2>(sums, names, grid2_);
    else prepareIn<3>(sums, names, grid3_);
  }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    const ImageGrid<D>& grid = [&]() -> const ImageGrid<D>& {
      if constexpr (D == 2) return grid2_;
      else return grid3_;
    }();
    s.imageOf<D>() =
        resample<D>(s.imageOf<D>().GetPointer(), grid, Interpolation::Nearest, s.kind != ImageKind::Binary, 0.0f);
  }

private:
  template <unsigned D>
  void prepareIn(const std::vector<CohortSummary>& sums, const std::vector<std::string>& names, ImageGrid<D>& grid) {
    auto gridFrom = [](const CohortSummary& s) {
      ImageGrid<D> g;
      for (unsigned d = 0; d < D; ++d) {
        g.origin[d] = s.numbers[2 * D + d];
        g.spacing[d] = s.numbers[3 * D + d];
      }
      return g;
    };
    const ImageGrid<D> first = gridFrom(sums[0]);
    PhysVec<D> lo = ImageGrid<D>::filled(std::numeric_limits<double>::infinity()),
               hi = ImageGrid<D>::filled(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < sums.size(); ++i) {
      const auto& n = sums[i].numbers;
      if (n[4 * D] != 1.0 || !gridFrom(sums[i]).latticeAligned(first))
        throw InvalidArgument("crop: subject " + names[i] + " is not on the same voxel lattice as subject " + names[0] +
                              " (spacing, direction or a fractional origin offset differ); add resample (and center) "
                              "before crop");
      for (unsigned d = 0; d < D; ++d) {
        lo[d] = std::min(lo[d], n[d]);
        hi[d] = std::max(hi[d], n[D + d]);
      }
    }
    grid = ImageGrid<D>();
    for (unsigned d = 0; d < D; ++d) {
      const double s = first.spacing[d], o = first.origin[d];
      const double k0 = std::floor((lo[d] - o) / s + 1e-6) - pad_, k1 = std::ceil((hi[d] - o) / s - 1e-6) + pad_;
      grid.origin[d] = o + k0 * s;
      grid.spacing[d] = s;
      grid.size[d] = std::size_t(k1 - k0 + 1);
    }
  }

  int pad_;
  ImageGrid<2> grid2_;
  ImageGrid<3> grid3_;
};
}  // namespace
std::unique_ptr<Step> make_crop(const Parameters& p) { return std::make_unique<CropStep>(p); }

}  // namespace pssm::groom
