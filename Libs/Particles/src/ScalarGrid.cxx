#include "pssm/Particles/ScalarGrid.h"

#include <Eigen/LU>
#include <cmath>

#include "pssm/Common/Exceptions.h"

namespace pssm {

template <unsigned D>
std::size_t ScalarGrid<D>::voxelCount() const {
  std::size_t n = 1;
  for (unsigned a = 0; a < D; ++a) n *= std::size_t(std::max(size[a], 0));
  return n;
}

template <unsigned D>
std::size_t ScalarGrid<D>::linearIndex(const std::array<int, D>& k) const {
  std::size_t idx = 0;
  for (int a = int(D) - 1; a >= 0; --a) idx = idx * std::size_t(size[a]) + std::size_t(k[a]);
  return idx;
}

template <unsigned D>
PointD<D> ScalarGrid<D>::physicalPoint(const std::array<int, D>& k) const {
  PointD<D> u;
  for (unsigned a = 0; a < D; ++a) u(a) = double(k[a]) * spacing(a);
  return origin + direction * u;
}

template <unsigned D>
PointD<D> ScalarGrid<D>::continuousIndex(const PointD<D>& x) const {
  const PointD<D> v = direction.inverse() * (x - origin);
  return v.cwiseQuotient(spacing);
}

template <unsigned D>
void ScalarGrid<D>::validate(const std::string& subject) const {
  for (unsigned a = 0; a < D; ++a) {
    if (size[a] < 4)
      throw InvalidArgument(subject + ": needs at least 4 voxels along axis " + std::to_string(a) +
                            ", has " + std::to_string(size[a]));
    if (!(spacing(a) > 0) || !std::isfinite(spacing(a)))
      throw InvalidArgument(subject + ": spacing along axis " + std::to_string(a) +
                            " must be positive and finite");
  }
  if (!origin.allFinite()) throw InvalidArgument(subject + ": origin is not finite");
  if (!direction.allFinite() ||
      (direction.transpose() * direction - MatrixD<D>::Identity()).norm() > 1e-6)
    throw InvalidArgument(subject + ": direction matrix is not orthonormal");
  if (values.size() != voxelCount())
    throw InvalidArgument(subject + ": " + std::to_string(values.size()) + " values for " +
                          std::to_string(voxelCount()) + " voxels");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InvalidArgument(subject + ": non-finite value at voxel " + std::to_string(i));
}

template <unsigned D>
ScalarGrid<D> ScalarGrid<D>::sample(const std::array<int, D>& size, const PointD<D>& spacing,
                                    const PointD<D>& origin,
                                    const std::function<double(const PointD<D>&)>& f) {
  ScalarGrid g;
  g.size = size;
  g.spacing = spacing;
  g.origin = origin;
  g.values.resize(g.voxelCount());
  std::array<int, D> k{};
  for (std::size_t i = 0; i < g.values.size(); ++i) {
    g.values[i] = float(f(g.physicalPoint(k)));
    for (unsigned a = 0; a < D; ++a) {  // advance the raster index, axis 0 fastest
      if (++k[a] < size[a]) break;
      k[a] = 0;
    }
  }
  return g;
}

template struct ScalarGrid<2>;
template struct ScalarGrid<3>;

}  // namespace pssm
