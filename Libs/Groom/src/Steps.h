#pragma once
// Internal: tables and factories of the built-in steps (StepCatalog.cxx lists them).
#include <algorithm>
#include <memory>

#include "pssm/Groom/Step.h"
#include "pssm/IO/Parameters.h"

namespace pssm::groom {

#define PSSM_DECLARE_STEP(id)             \
  const ParameterTable& id##Table();      \
  std::unique_ptr<Step> make_##id(const Parameters& p);
PSSM_DECLARE_STEP(binarize)
PSSM_DECLARE_STEP(isolate)
PSSM_DECLARE_STEP(fill_holes)
PSSM_DECLARE_STEP(resample)
PSSM_DECLARE_STEP(pad)
PSSM_DECLARE_STEP(center)
PSSM_DECLARE_STEP(crop)
PSSM_DECLARE_STEP(reflect)
PSSM_DECLARE_STEP(antialias)
PSSM_DECLARE_STEP(distance)
PSSM_DECLARE_STEP(blur)
PSSM_DECLARE_STEP(align)
PSSM_DECLARE_STEP(surface)
#undef PSSM_DECLARE_STEP

/// Voxel volume (pixel area in 2D) and smallest spacing of an image.
template <unsigned D>
double voxelVolume(const FloatImage<D>* image) {
  double v = 1;
  for (unsigned d = 0; d < D; ++d) v *= image->GetSpacing()[d];
  return v;
}
template <unsigned D>
double minSpacing(const FloatImage<D>* image) {
  double h = image->GetSpacing()[0];
  for (unsigned d = 1; d < D; ++d) h = std::min(h, double(image->GetSpacing()[d]));
  return h;
}
Matrix4 translation(double x, double y, double z);

/// Base of the steps written once for both dimensions: `Derived` defines
/// `template <unsigned D> void applyIn(SubjectState&) const` (and, for cohort steps,
/// `template <unsigned D> CohortSummary summarizeIn(const SubjectState&) const`); this base runs
/// the instance matching the subject's dimension.
template <class Derived>
class StepIn2DAnd3D : public Step {
public:
  void apply(SubjectState& s) const override {
    if (s.dimension == 2) self().template applyIn<2>(s);
    else self().template applyIn<3>(s);
  }
  CohortSummary summarize(const SubjectState& s) const override {
    CohortSummary out = s.dimension == 2 ? self().template summarizeIn<2>(s) : self().template summarizeIn<3>(s);
    out.dimension = s.dimension;
    return out;
  }
  template <unsigned D>
  CohortSummary summarizeIn(const SubjectState&) const {
    return {};
  }

private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};


}  // namespace pssm::groom
