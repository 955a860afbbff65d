#include "pssm/Optimize/ShapeModelRegistry.h"

#include "pssm/Common/Exceptions.h"

namespace pssm {

namespace {
std::shared_ptr<ShapeModel> makeMean(const ShapeModelInput&, int) { return std::make_shared<MeanShapeModel>(); }
}  // namespace

const std::vector<ShapeModelType>& shapeModelTypes() {
  // The registration list: one line per model.
  static const std::vector<ShapeModelType> types{
      {"mean", "the ensemble mean (the reference system's model)", &makeMean},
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
