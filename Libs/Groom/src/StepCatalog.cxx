#include "pssm/Groom/StepCatalog.h"

#include <algorithm>

#include "Steps.h"
#include "pssm/Image/LevelSet.h"

namespace pssm::groom {

const char* kindName(ImageKind k) {
  switch (k) {
    case ImageKind::Raw: return "raw segmentation";
    case ImageKind::Binary: return "binary segmentation";
    case ImageKind::LevelSet: return "level set";
    case ImageKind::Distance: return "distance transform";
  }
  return "?";
}

bool insideIsBelow(ImageKind kind) { return kind != ImageKind::Binary && kind != ImageKind::Raw; }

template <unsigned D>
typename FloatImage<D>::Pointer insideLevelSet(const SubjectState& s) {
  if (s.kind == ImageKind::Binary) return binaryToLevelSet<D>(s.imageOf<D>().GetPointer());
  return s.imageOf<D>();
}
template FloatImage2::Pointer insideLevelSet<2>(const SubjectState&);
template FloatImage3::Pointer insideLevelSet<3>(const SubjectState&);

Matrix4 translation(double x, double y, double z) {
  Matrix4 T = Matrix4::Identity();
  T(0, 3) = x;
  T(1, 3) = y;
  T(2, 3) = z;
  return T;
}

const std::vector<StepInfo>& stepCatalog() {
  static const std::vector<StepInfo> catalog = {
      {"binarize", "select one label (or threshold) and reject non-binary input", binarizeTable, make_binarize},
      {"isolate", "keep the largest connected component", isolateTable, make_isolate},
      {"fill_holes", "fill interior holes", fill_holesTable, make_fill_holes},
      {"resample", "binary-aware isotropic resampling", resampleTable, make_resample},
      {"pad", "pad every side", padTable, make_pad},
      {"center", "move the centre of mass or box centre to the origin", centerTable, make_center},
      {"crop", "crop every subject to one common box", cropTable, make_crop},
      {"reflect", "mirror chosen subjects about an axis", reflectTable, make_reflect},
      {"antialias", "antialias the binary into a smooth level set", antialiasTable, make_antialias},
      {"distance", "signed distance transform", distanceTable, make_distance},
      {"blur", "Gaussian blur (physical sigma or auto)", blurTable, make_blur},
      {"align", "rigid/similarity ICP alignment to a reference", alignTable, make_align},
      {"surface", "extract, smooth and decimate the surface mesh", surfaceTable, make_surface},
  };
  return catalog;
}

const StepInfo* findStep(const std::string& name) {
  for (const auto& s : stepCatalog())
    if (s.name == name) return &s;
  return nullptr;
}

std::unique_ptr<Step> makeDefaultStep(const std::string& name) {
  const StepInfo* info = findStep(name);
  if (!info) throw InvalidArgument("unknown groom step '" + name + "'");
  Parameters p(info->table());
  std::vector<ParseIssue> issues;
  p.validate(issues, {});
  if (!issues.empty()) throw ParseError(issues);
  return info->make(p);
}

}  // namespace pssm::groom
