// Steps that change the grid or the position: resample, center, crop.
#include <algorithm>
#include <cmath>
#include <limits>

#include "Steps.h"
#include "pssm/Common/Exceptions.h"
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
class ResampleStep : public Step {
public:
  explicit ResampleStep(const Parameters& p)
      : spacing_(p.getDouble("spacing")), cap_(p.getDouble("max_spacing")),
        iterations_(p.getInt("antialias_iterations")), rms_(p.getDouble("antialias_max_rms")) {}
  std::string name() const override { return "resample"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  bool needsCohort() const override { return spacing_ == 0; }
  CohortSummary summarize(const SubjectState& s) const override { return {{minSpacing(s.image.GetPointer())}, {}}; }
  void prepare(const std::vector<CohortSummary>& summaries, const std::vector<std::string>&) override {
    double finest = std::numeric_limits<double>::infinity();
    for (const auto& s : summaries) finest = std::min(finest, s.numbers.at(0));
    if (cap_ > 0) finest = std::min(finest, cap_);
    chosen_ = finest;
  }
  void apply(SubjectState& s) const override {
    const double sp = spacing_ > 0 ? spacing_ : chosen_;
    if (!(sp > 0)) throw InvalidArgument("resample: the cohort spacing was not determined");
    const ImageGrid<3> in = gridOf<3>(s.image.GetPointer());
    const ImageGrid<3> out = isotropicCoveringGrid<3>(in, sp);
    if (out == in) return;
    if (s.kind == ImageKind::Binary)
      s.image = resampleBinary<3>(s.image.GetPointer(), out, iterations_, rms_);
    else
      s.image = resample<3>(s.image.GetPointer(), out, Interpolation::Linear, true);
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
class CenterStep : public Step {
public:
  explicit CenterStep(const Parameters& p) : bbox_(p.getString("method") == "bbox"), snap_(p.getBool("snap_to_grid")) {}
  std::string name() const override { return "center"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  void apply(SubjectState& s) const override {
    auto ls = insideLevelSet(s);
    PhysVec<3> c{}, lo{}, hi{};
    bool ok = false;
    if (bbox_) {
      ok = boundingBoxBelow<3>(ls.GetPointer(), 0.0f, lo, hi);
      for (unsigned d = 0; d < 3; ++d) c[d] = 0.5 * (lo[d] + hi[d]);
    } else {
      ok = centerOfMassBelow<3>(ls.GetPointer(), 0.0f, c);
    }
    if (!ok) throw InvalidArgument("center: the shape is empty");
    const ImageGrid<3> g = gridOf<3>(s.image.GetPointer());
    if (snap_ && g.identityDirection())
      for (unsigned d = 0; d < 3; ++d) c[d] = g.origin[d] - g.spacing[d] * std::round((g.origin[d] - c[d]) / g.spacing[d]);
    auto origin = s.image->GetOrigin();
    for (unsigned d = 0; d < 3; ++d) origin[d] -= c[d];
    s.image->SetOrigin(origin);
    s.toOriginal = s.toOriginal * translation(c[0], c[1], c[2]);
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
class CropStep : public Step {
public:
  explicit CropStep(const Parameters& p) : pad_(p.getInt("pad")) {}
  std::string name() const override { return "crop"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  bool needsCohort() const override { return true; }
  CohortSummary summarize(const SubjectState& s) const override {
    auto ls = insideLevelSet(s);
    PhysVec<3> lo{}, hi{};
    if (!boundingBoxBelow<3>(ls.GetPointer(), 0.0f, lo, hi)) throw InvalidArgument("crop: the shape is empty");
    const ImageGrid<3> g = gridOf<3>(s.image.GetPointer());
    CohortSummary out;
    out.numbers = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
    for (unsigned d = 0; d < 3; ++d) out.numbers.push_back(g.origin[d]);
    for (unsigned d = 0; d < 3; ++d) out.numbers.push_back(g.spacing[d]);
    out.numbers.push_back(g.identityDirection() ? 1.0 : 0.0);
    return out;
  }
  void prepare(const std::vector<CohortSummary>& sums, const std::vector<std::string>& names) override {
    if (sums.empty()) return;
    auto gridFrom = [](const CohortSummary& s) {
      ImageGrid<3> g;
      for (unsigned d = 0; d < 3; ++d) {
        g.origin[d] = s.numbers[6 + d];
        g.spacing[d] = s.numbers[9 + d];
      }
      return g;
    };
    const ImageGrid<3> first = gridFrom(sums[0]);
    PhysVec<3> lo = ImageGrid<3>::filled(std::numeric_limits<double>::infinity()),
               hi = ImageGrid<3>::filled(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < sums.size(); ++i) {
      const auto& n = sums[i].numbers;
      if (n[12] != 1.0 || !gridFrom(sums[i]).latticeAligned(first))
        throw InvalidArgument("crop: subject " + names[i] + " is not on the same voxel lattice as subject " + names[0] +
                              " (spacing, direction or a fractional origin offset differ); add resample (and center) "
                              "before crop");
      for (unsigned d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], n[d]);
        hi[d] = std::max(hi[d], n[3 + d]);
      }
    }
    grid_ = ImageGrid<3>();
    for (unsigned d = 0; d < 3; ++d) {
      const double s = first.spacing[d], o = first.origin[d];
      const double k0 = std::floor((lo[d] - o) / s + 1e-6) - pad_, k1 = std::ceil((hi[d] - o) / s - 1e-6) + pad_;
      grid_.origin[d] = o + k0 * s;
      grid_.spacing[d] = s;
      grid_.size[d] = std::size_t(k1 - k0 + 1);
    }
  }
  void apply(SubjectState& s) const override {
    s.image = resample<3>(s.image.GetPointer(), grid_, Interpolation::Nearest, s.kind != ImageKind::Binary, 0.0f);
  }

private:
  int pad_;
  ImageGrid<3> grid_;
};
}  // namespace
std::unique_ptr<Step> make_crop(const Parameters& p) { return std::make_unique<CropStep>(p); }

}  // namespace pssm::groom
