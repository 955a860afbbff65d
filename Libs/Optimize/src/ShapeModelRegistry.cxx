#include "pssm/Optimize/ShapeModelRegistry.h"

#include "pssm/Common/Exceptions.h"
#include "pssm/Optimize/TimeShapeModels.h"

namespace pssm {

namespace {
std::shared_ptr<ShapeModel> makeMean(const ShapeModelInput&, int) { return std::make_shared<MeanShapeModel>(); }

Vector explanatoryOf(const ShapeModelInput& in, int shapes, const char* model) {
  if (in.explanatory.empty())
    throw InvalidArgument(std::string("<shape_model> ") + model + " needs <explanatory_variable> (one value per shape)");
  if (shapes > 0 && int(in.explanatory.size()) != shapes)
    throw InvalidArgument("<explanatory_variable> has " + std::to_string(in.explanatory.size()) + " values for " +
                          std::to_string(shapes) + " shapes");
  return Eigen::Map<const Vector>(in.explanatory.data(), Eigen::Index(in.explanatory.size()));
}

std::shared_ptr<ShapeModel> makeRegression(const ShapeModelInput& in, int shapes) {
  return std::make_shared<RegressionShapeModel>(explanatoryOf(in, shapes, "regression"));
}

std::shared_ptr<ShapeModel> makeMixedEffects(const ShapeModelInput& in, int shapes) {
  const Vector t = explanatoryOf(in, shapes, "mixed_effects");
  if (in.subjects.size() != std::size_t(t.size()))
    throw InvalidArgument("<shape_model> mixed_effects needs a subject per shape (<timepts_per_subject>): " +
                          std::to_string(in.subjects.size()) + " for " + std::to_string(t.size()) + " shapes");
  MixedEffectsOptions o;
  o.iterations = in.mixedEffectsIterations;
  o.tolerance = in.mixedEffectsTolerance;
  o.warmIterations = in.mixedEffectsWarmIterations;
  return std::make_shared<MixedEffectsShapeModel>(t, in.subjects, o);
}
}  // namespace

const std::vector<ShapeModelType>& shapeModelTypes() {
  // The registration list: one line per model.
  static const std::vector<ShapeModelType> types{
      {"mean", "the ensemble mean (the reference system's model)", &makeMean},
      {"regression", "linear regression on <explanatory_variable> (dissertation ch. 3)", &makeRegression},
      {"mixed_effects", "linear mixed effects over subjects and <explanatory_variable> (dissertation ch. 4)",
       &makeMixedEffects},
  };
  return types;
}

std::string shapeModelNames() {
  std::string s;
  for (const auto& t : shapeModelTypes()) s += (s.empty() ? "" : ", ") + t.name;
  return s;
}

const ShapeModelType& shapeModelType(const std::string& name) {
  for (const auto& t : shapeModelTypes())
    if (t.name == name) return t;
  throw InvalidArgument("<shape_model> '" + name + "' is not a shape model (known: " + shapeModelNames() + ")");
}

}  // namespace pssm
