// blur (physical sigma or auto from the local feature size) and reflect.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <vector>

#include "Steps.h"
#include "pssm/Common/Exceptions.h"
#include "pssm/Common/Logger.h"
#include "pssm/Image/FeatureSize.h"
#include "pssm/Image/Geometry.h"
#include "pssm/Image/LevelSet.h"

namespace pssm::groom {

const ParameterTable& blurTable() {
  static const ParameterTable t = [] {
    ParameterTable t(
        "groom_blur",
        "Gaussian blur of the distance transform. sigma is in physical units, or 'auto': sigma = "
        "auto_fraction x the shape's local feature size (the smallest medial radius inside or outside, i.e. half "
        "the thinnest wall or narrowest gap, see estimateFeatureSize), capped at auto_max_voxels voxels. A wall of half thickness t vanishes "
        "under blur once sigma > 1.25 t; auto_fraction 0.5 keeps a 2.5x margin. See docs/algorithms/grooming.md.");
    t.add("sigma", ParamType::String, "auto", "Standard deviation (physical units, or voxels with sigma_in_voxels), or auto.");
    t.add("sigma_in_voxels", ParamType::Bool, "false",
          "Read a numeric sigma in voxels of the smallest spacing (the reference system's v1.4 meaning).");
    t.add("auto_fraction", ParamType::Double, "0.5", "auto: sigma as a fraction of the local feature size.")
        .range(0.01, 1.25);
    t.add("auto_max_voxels", ParamType::Double, "2", "auto: largest sigma, in voxels of the smallest spacing.")
        .range(0.01, 100);
    t.add("preserve_volume", ParamType::Bool, "true",
          "Shift the blurred function by the constant that restores the interior volume before the blur (a "
          "blurred distance function shrinks convex parts by about sigma^2 x mean curvature).");
    t.add("max_shift_voxels", ParamType::Double, "0.45",
          "Limit the change of every voxel's value to this many voxels (of the smallest spacing), so the "
          "surface moves at most this far from the unblurred one: the blur removes ripples below that size "
          "but cannot move walls or open holes. 0 = no limit (the reference system's plain blur).")
        .range(0, 1000);
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const std::string s = p.getString("sigma");
      double v = 0;
      if (s != "auto" && (!parseDoubleStrict(s, v) || !(v > 0)))
        issues.push_back(p.issue("sigma", "<sigma> must be 'auto' or a positive number, got '" + s + "'"));
    });
    return t;
  }();
  return t;
}

namespace {
class BlurStep : public StepIn2DAnd3D<BlurStep> {
public:
  explicit BlurStep(const Parameters& p)
      : automatic_(p.getString("sigma") == "auto"), inVoxels_(p.getBool("sigma_in_voxels")),
        fraction_(p.getDouble("auto_fraction")), maxVoxels_(p.getDouble("auto_max_voxels")),
        preserve_(p.getBool("preserve_volume")), maxShift_(p.getDouble("max_shift_voxels")) {
    if (!automatic_) parseDoubleStrict(p.getString("sigma"), sigma_);
  }
  std::string name() const override { return "blur"; }
  bool accepts(ImageKind k) const override { return k == ImageKind::Distance; }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    typename FloatImage<D>::Pointer& image = s.imageOf<D>();
    const double h = minSpacing<D>(image.GetPointer());
    double sigma = inVoxels_ ? sigma_ * h : sigma_;
    if (automatic_) {
      const FeatureSizeEstimate est = estimateFeatureSize<D>(image.GetPointer());
      sigma = std::min(fraction_ * est.localFeatureSize, maxVoxels_ * h);
      log::info("subject " + s.name + ": blur auto sigma " + formatDouble(sigma) + " (local feature size " +
                formatDouble(est.localFeatureSize) + (est.insideMin ? ", a wall" : ", a gap") + ")");
      if (sigma < 0.05 * h) {
        s.warnings.push_back("blur: local feature size " + formatDouble(est.localFeatureSize) +
                             " is below a voxel; blur skipped");
        return;
      }
    }
    const double before = preserve_ ? levelSetVolume<D>(image.GetPointer(), h) : 0.0;
    typename FloatImage<D>::Pointer original = image;
    image = gaussianBlur<D>(original.GetPointer(), sigma);
    if (preserve_ && !shiftToVolume<D>(image.GetPointer(), before, h))
      s.warnings.push_back("blur: interior volume could not be restored within 3 voxels; left unshifted");
    if (maxShift_ > 0) {
      const float m = float(maxShift_ * h);
      float* out = image->GetBufferPointer();
      const float* in = original->GetBufferPointer();
      const std::size_t n = original->GetLargestPossibleRegion().GetNumberOfPixels();
      for (std::size_t i = 0; i < n; ++i) out[i] = in[i] + std::clamp(out[i] - in[i], -m, m);
    }
  }

private:
  bool automatic_, inVoxels_;
  double sigma_ = 0, fraction_, maxVoxels_;
  bool preserve_;
  double maxShift_;
};
}  // namespace
std::unique_ptr<Step> make_blur(const Parameters& p) { return std::make_unique<BlurStep>(p); }

// ---- reflect -------------------------------------------------------------------------------------
const ParameterTable& reflectTable() {
  static const ParameterTable t = [] {
    ParameterTable t("groom_reflect",
                     "Mirrors the listed subjects (e.g. left structures among right ones) about the plane through "
                     "the physical origin perpendicular to axis; run after center so that plane passes through the "
                     "shape. Needs identity image directions (resample first otherwise).");
    t.add("axis", ParamType::String, "X", "X, Y or Z (2D images: X or Y).");
    t.add("subjects", ParamType::StringList, "", "Names of the subjects to reflect (input file names without extension).");
    t.addNoDefault("subjects_file", ParamType::Path,
                   "A table of subjects: lines 'name,flag' (flag 1 = reflect, 0 = keep; a first line whose flag is "
                   "not 0/1 is a header) or just 'name'; '#' starts a comment line. Adds to subjects.")
        .input();
    t.addCheck([](const Parameters& p, std::vector<ParseIssue>& issues) {
      const std::string a = p.getString("axis");
      if (a != "X" && a != "Y" && a != "Z") issues.push_back(p.issue("axis", "<axis> must be X, Y or Z, got '" + a + "'"));
    });
    return t;
  }();
  return t;
}
namespace {
class ReflectStep : public StepIn2DAnd3D<ReflectStep> {
public:
  explicit ReflectStep(const Parameters& p) {
    const std::string a = p.getString("axis");
    axis_ = a == "X" ? 0u : a == "Y" ? 1u : 2u;
    for (const auto& s : p.getStringList("subjects")) subjects_.insert(s);
    if (p.has("subjects_file")) readTable(p.getPath("subjects_file"));
  }
  std::string name() const override { return "reflect"; }
  bool accepts(ImageKind k) const override { return k != ImageKind::Raw; }
  std::string refuses(unsigned dimension) const override {
    if (axis_ < dimension) return {};
    return "axis Z has no meaning in a 2D image (a 2D shape is mirrored about the line x = 0 with axis X, y = 0 "
           "with axis Y)";
  }
  void checkSubjects(const std::vector<std::string>& names) const override {
    const std::set<std::string> known(names.begin(), names.end());
    for (const auto& s : subjects_)
      if (!known.count(s)) throw InvalidArgument("reflect: subject '" + s + "' is not in the cohort");
  }
  template <unsigned D>
  void applyIn(SubjectState& s) const {
    if (!subjects_.count(s.name)) return;
    s.imageOf<D>() = reflectAboutOrigin<D>(s.imageOf<D>().GetPointer(), axis_);
    Matrix4 R = Matrix4::Identity();
    R(axis_, axis_) = -1;
    s.toOriginal = s.toOriginal * R;
  }
private:
  void readTable(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw IOError(path + ": cannot read the reflect table");
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      auto trim = [](std::string s) {
        const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
        return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
      };
      line = trim(line);
      if (line.empty() || line[0] == '#') continue;
      const auto comma = line.find(',');
      const std::string name = trim(line.substr(0, comma));
      const std::string flag = comma == std::string::npos ? "1" : trim(line.substr(comma + 1));
      if (flag == "1") subjects_.insert(name);
      else if (flag != "0" && n != 1)
        throw ParseError(path, n, "", "reflect flag must be 0 or 1, got '" + flag + "'");
    }
  }
  unsigned axis_;
  std::set<std::string> subjects_;
};
}  // namespace
std::unique_ptr<Step> make_reflect(const Parameters& p) { return std::make_unique<ReflectStep>(p); }

}  // namespace pssm::groom
