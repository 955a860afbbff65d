#pragma once
// Internal: tables and factories of the built-in steps (StepCatalog.cxx lists them).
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

/// Voxel volume and smallest spacing of an image.
double voxelVolume(const FloatImage3* image);
double minSpacing(const FloatImage3* image);
Matrix4 translation(double x, double y, double z);


}  // namespace pssm::groom
