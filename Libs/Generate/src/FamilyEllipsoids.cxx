// Spheres of given radii and ellipsoids with independently drawn radii.
#include "FamilyInternal.h"

namespace pssm::generate {

using detail::centerOf;
using detail::groupValue;

void drawSpheresOrEllipsoids(const GenerateOptions& o, Random& rng, Cohort& c) {
  const bool spheres = o.family == Family::Sphere;
  const int n = spheres ? static_cast<int>(o.sphereRadii.size()) : o.count;
  const std::string prefix = o.prefix.empty() ? familyName(o.family) : o.prefix;
  c.valueColumns = spheres ? std::vector<std::string>{"radius"} : std::vector<std::string>{"a", "b", "c"};
  const Vector3 center = centerOf<3>(o);
  const PointMatrix directions = fibonacciSphere(o.groundTruthPoints);
  for (int k = 0; k < n; ++k) {
    ShapeRecord r;
    r.name = shapeName(prefix, k, n);
    r.group = groupOf(k, n, o.groups);
    Vector3 radii;
    if (spheres) {
      radii.setConstant(o.sphereRadii[static_cast<size_t>(k)]);
      r.values = {radii[0]};
    } else {
      for (int a = 0; a < 3; ++a)
        radii[a] = detail::uniform(rng, groupValue(o.radiusMin, r.group, 3, a), groupValue(o.radiusMax, r.group, 3, a));
      r.values = {radii[0], radii[1], radii[2]};
    }
    auto shape = std::make_shared<Ellipsoid>(center, radii);
    r.points.resize(directions.rows(), 3);
    for (Eigen::Index i = 0; i < directions.rows(); ++i)
      r.points.row(i) = (center + radii.cwiseProduct(directions.row(i).transpose())).transpose();
    r.shape3 = shape;
    c.shapes.push_back(std::move(r));
  }
}

}  // namespace pssm::generate
