// Steps that work on one subject's image alone: binarize, isolate, fill_holes, pad, antialias, distance.
#include <sstream>

#include "Steps.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Memory.h"
#include "pssm/Image/Binary.h"
#include "pssm/Image/Geometry.h"
#include "pssm/Image/LevelSet.h"
#include "pssm/IO/Parameters.h"

namespace pssm::groom {

static std::string listValues(const std::vector<float>& v, std::size_t max) {
  std::ostringstream o;
  for (std::size_t i = 0; i < v.size() && i < max; ++i) o << (i ? ", " : "") << formatDouble(v[i]);
  if (v.size() > max) o << ", ...";
  return o.str();
}

// ---- binarize ----------------------------------------------------------------------------------
const ParameterTable& binarizeTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_binarize",
                     "Turns the input label map into a 0/1 segmentation. Runs first; the pipeline inserts it with "
                     "defaults when the step list does not start with it.");
    t.addNoDefault("label", ParamType::Double,
                   "Voxels equal to this value are the shape. Without it (and without threshold) the input must hold "
                   "exactly one value besides the background.");
    t.addNoDefault("threshold", ParamType::Double, "Voxels strictly greater than this value are the shape.");
    t.add("background", ParamType::Double, "0", "Value of background voxels.");
    t.add("strict", ParamType::Bool, "false",
          "With label: reject voxels holding anything other than background or label (a binary is expected).");
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      if (p.given("label") && p.given("threshold"))
        issues.push_back(p.issue("threshold", "give either <label> or <threshold>, not both"));
    });
    return t;
  }();
  return t;
}

namespace {
class BinarizeStep : public StepIn2DAnd3D<BinarizeStep> {
public:
  explicit BinarizeStep(const Parameters& p)
      : hasLabel_(p.has("label")), hasThreshold_(p.has("threshold")),
        label_(hasLabel_ ? float(p.getDouble("label")) : 0.f),
        threshold_(hasThreshold_ ? float(p.getDouble("threshold")) : 0.f),
        background_(float(p.getDouble("background"))), strict_(p.getBool("strict")) {}
  std::string name() const override { return "binarize"; }
  bool accepts(ImageKind k) const override { return k == ImageKind::Raw; }
  ImageKind produces(ImageKind) const override { return ImageKind::Binary; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    typename FloatImage<D>::Pointer& image = s.imageOf<D>();
    typename FloatImage<D>::Pointer out;
    std::string what;
    if (hasThreshold_) {
      out = thresholdAbove<D>(image.GetPointer(), threshold_);
      what = "no voxel is above the threshold " + formatDouble(threshold_);
    } else {
      float label = label_;
      if (!hasLabel_ || strict_) {
        std::vector<float> values = distinctValues<D>(image.GetPointer(), 16), others;
        for (float v : values)
          if (v != background_ && !(hasLabel_ && v == label_)) others.push_back(v);
        if (hasLabel_ && !others.empty())
          throw InvalidArgument("not a binary segmentation: voxel values " + listValues(others, 6) +
                                " are neither the background " + formatDouble(background_) + " nor the foreground " +
                                formatDouble(label_));
        if (!hasLabel_) {
          if (others.empty())
            throw InvalidArgument("empty segmentation: every voxel is background (" + formatDouble(background_) + ")");
          if (others.size() > 1)
            throw InvalidArgument("several labels (" + listValues(others, 6) +
                                  ") and no label chosen: set <label> in the binarize step");
          label = others.front();
        }
      }
      out = selectLabel<D>(image.GetPointer(), label);
      what = "no voxel has the label " + formatDouble(label);
    }
    const std::size_t n = countForeground<D>(out.GetPointer());
    if (n == 0) throw InvalidArgument("empty segmentation: " + what);
    s.inputVolume = double(n) * voxelVolume<D>(out.GetPointer());
    image = out;
    s.kind = ImageKind::Binary;
  }

private:
  bool hasLabel_, hasThreshold_;
  float label_, threshold_, background_;
  bool strict_;
};
}  // namespace
std::unique_ptr<Step> make_binarize(const Parameters& p) { return std::make_unique<BinarizeStep>(p); }

// ---- isolate, fill_holes -------------------------------------------------------------------------
const ParameterTable& isolateTable() {
  static const ParameterTable t("groom_isolate",
                                "Keeps the largest connected component of the segmentation (26-connected in 3D, 8-connected "
                                "in 2D); "
                                "a warning names how many components were dropped.");
  return t;
}
const ParameterTable& fill_holesTable() {
  static const ParameterTable t("groom_fill_holes",
                                "Fills interior holes: background not face-connected to the image border becomes "
                                "foreground.");
  return t;
}

namespace {
class IsolateStep : public StepIn2DAnd3D<IsolateStep> {
public:
  std::string name() const override { return "isolate"; }
  bool accepts(ImageKind k) const override { return k == ImageKind::Binary; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    std::size_t n = 0;
    s.imageOf<D>() = largestComponent<D>(s.imageOf<D>().GetPointer(), &n);
    if (n > 1) s.warnings.push_back("isolate: kept the largest of " + std::to_string(n) + " components");
  }
};
class FillHolesStep : public StepIn2DAnd3D<FillHolesStep> {
public:
  std::string name() const override { return "fill_holes"; }
  bool accepts(ImageKind k) const override { return k == ImageKind::Binary; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    std::size_t n = 0;
    s.imageOf<D>() = fillHoles<D>(s.imageOf<D>().GetPointer(), &n);
    if (n > 0) s.warnings.push_back("fill_holes: filled " + std::to_string(n) + " voxels");
  }
};
}  // namespace
std::unique_ptr<Step> make_isolate(const Parameters&) { return std::make_unique<IsolateStep>(); }
std::unique_ptr<Step> make_fill_holes(const Parameters&) { return std::make_unique<FillHolesStep>(); }

// ---- pad -----------------------------------------------------------------------------------------
const ParameterTable& padTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_pad",
                     "Pads every side of the image. Binaries are padded with background; level sets and distance "
                     "transforms repeat their edge voxels so the sign stays right.");
    t.add("voxels", ParamType::Int, "10", "Voxels added on each side.").range(0, 10000);
    return t;
  }();
  return t;
}
namespace {
class PadStep : public StepIn2DAnd3D<PadStep> {
public:
  explicit PadStep(const Parameters& p) : voxels_(unsigned(p.getInt("voxels"))) {}
  std::string name() const override { return "pad"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    if (voxels_ == 0) return;
    // the padded image (floats), before ITK allocates it
    const auto size = s.imageOf<D>()->GetLargestPossibleRegion().GetSize();
    double voxels = 1;
    std::string dims;
    for (unsigned d = 0; d < D; ++d) {
      voxels *= double(size[d]) + 2.0 * voxels_;
      dims += (d ? "x" : "") + std::to_string(size[d] + 2 * voxels_);
    }
    ensureMemoryFits(voxels * sizeof(float),
                     "step <pad>: voxels " + std::to_string(voxels_) + " gives an image of " + dims + " voxels");
    s.imageOf<D>() = padImage<D>(s.imageOf<D>().GetPointer(), voxels_, s.kind != ImageKind::Binary);
  }

private:
  unsigned voxels_;
};
}  // namespace
std::unique_ptr<Step> make_pad(const Parameters& p) { return std::make_unique<PadStep>(p); }

// ---- antialias -----------------------------------------------------------------------------------
const ParameterTable& antialiasTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_antialias",
                     "ITK's AntiAliasBinaryImageFilter (the r-tightening equivalent): a smooth level set whose zero "
                     "crossing stays inside each boundary voxel's band. Output: negative inside, voxel units.");
    t.add("iterations", ParamType::Int, "50", "Maximum number of iterations.").range(1, 100000);
    t.add("max_rms", ParamType::Double, "0.01",
          "Stop when the RMS change of an iteration falls below this (0: always run every iteration).")
        .range(0, 1);
    t.add("preserve_volume", ParamType::Bool, "true",
          "Shift the level set by the constant (at most a voxel or so) that restores the binary's voxel volume: "
          "the curvature-minimising antialias otherwise shrinks convex and thin shapes by up to half a voxel.");
    return t;
  }();
  return t;
}
namespace {
class AntialiasStep : public StepIn2DAnd3D<AntialiasStep> {
public:
  explicit AntialiasStep(const Parameters& p)
      : iterations_(p.getInt("iterations")), rms_(p.getDouble("max_rms")), preserve_(p.getBool("preserve_volume")) {}
  std::string name() const override { return "antialias"; }
  bool accepts(ImageKind k) const override { return k == ImageKind::Binary; }
  ImageKind produces(ImageKind) const override { return ImageKind::LevelSet; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    typename FloatImage<D>::Pointer& image = s.imageOf<D>();
    const double target = double(countForeground<D>(image.GetPointer())) * voxelVolume<D>(image.GetPointer());
    image = antialias<D>(image.GetPointer(), iterations_, rms_);
    s.kind = ImageKind::LevelSet;
    // the level set is in voxel units: h = 1
    if (preserve_ && !shiftToVolume<D>(image.GetPointer(), target, 1.0))
      s.warnings.push_back("antialias: the binary's volume could not be restored; left unshifted");
  }

private:
  int iterations_;
  double rms_;
  bool preserve_;
};
}  // namespace
std::unique_ptr<Step> make_antialias(const Parameters& p) { return std::make_unique<AntialiasStep>(p); }

// ---- distance ------------------------------------------------------------------------------------
const ParameterTable& distanceTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_distance",
                     "Signed distance transform in physical units (negative inside) to the isovalue crossing of the "
                     "level set, located with sub-voxel interpolation and propagated by fast marching. On a binary "
                     "the surface is taken midway between inside and outside voxel centres.");
    t.add("isovalue", ParamType::Double, "0", "Level of the input level set taken as the surface.");
    return t;
  }();
  return t;
}
namespace {
class DistanceStep : public StepIn2DAnd3D<DistanceStep> {
public:
  explicit DistanceStep(const Parameters& p) : isovalue_(p.getDouble("isovalue")) {}
  std::string name() const override { return "distance"; }
  bool accepts(ImageKind k) const override { return k == ImageKind::Binary || k == ImageKind::LevelSet; }
  ImageKind produces(ImageKind) const override { return ImageKind::Distance; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    auto ls = insideLevelSet<D>(s);
    s.imageOf<D>() = signedDistance<D>(ls.GetPointer(), s.kind == ImageKind::Binary ? 0.0 : isovalue_);
    s.kind = ImageKind::Distance;
  }

private:
  double isovalue_;
};
}  // namespace
std::unique_ptr<Step> make_distance(const Parameters& p) { return std::make_unique<DistanceStep>(p); }

}  // namespace pssm::groom
