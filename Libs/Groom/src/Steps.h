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
/// Partial-volume interior volume of a negative-inside function whose values are in units of `h`.
double levelSetVolume(const FloatImage3* image, double h);
/// Add the constant (|c| <= 3h) that makes levelSetVolume(image, h) equal `target`; returns false
/// (image unchanged) when no such constant exists.
bool restoreVolume(FloatImage3* image, double target, double h);

}  // namespace pssm::groom
