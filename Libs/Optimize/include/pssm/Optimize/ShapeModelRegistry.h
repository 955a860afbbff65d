#pragma once
// Shape models by name: the model whose residuals the optimization phase's ensemble entropy
// measures (pssm/Optimize/ShapeSpaceTerms.h). "mean", "regression" and "mixed_effects"
// (TimeShapeModels.h) are registered; a new model is a ShapeModel subclass in its own files plus
// one line in ShapeModelRegistry.cxx's list. The <shape_model> tag and ScheduleOptions::shapeModel name one.
#include <memory>
#include <string>
#include <vector>

#include "pssm/Optimize/ShapeSpaceTerms.h"

namespace pssm {

/// Per-shape data a model may need, in shape order (empty when not given).
struct ShapeModelInput {
  std::vector<double> explanatory;  ///< one covariate (e.g. age, time) per shape
  std::vector<std::string> subjects;  ///< subject id per shape (longitudinal models)
  /// mixed_effects: EM iterations per coordinate and fit (the reference: a fixed 50), and the
  /// tolerance that may stop them earlier (0: never; MixedEffectsOptions in TimeShapeModels.h)
  int mixedEffectsIterations = 50;
  double mixedEffectsTolerance = 0;
  int mixedEffectsWarmIterations = 5;  ///< MixedEffectsOptions::warmIterations
};

struct ShapeModelType {
  std::string name;
  std::string description;  ///< one line for --help and the generated docs
  /// Build the model for `shapes` shapes; throws InvalidArgument naming what is missing.
  std::shared_ptr<ShapeModel> (*make)(const ShapeModelInput& input, int shapes);
};

/// Every registered model, in registration order.
const std::vector<ShapeModelType>& shapeModelTypes();
/// The model named `name`; InvalidArgument listing the known names when there is none.
const ShapeModelType& shapeModelType(const std::string& name);
/// "mean, regression, ..." (for messages and docs).
std::string shapeModelNames();

}  // namespace pssm
