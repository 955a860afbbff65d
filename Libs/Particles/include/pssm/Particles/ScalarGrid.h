#pragma once
// A dense scalar image in plain C++ (no ITK): the distance transform a domain samples.
// Voxel k = (k0, k1[, k2]) sits at physical point origin + direction * diag(spacing) * k;
// values are stored with k0 fastest.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "pssm/Particles/Geometry.h"

namespace pssm {

template <unsigned D>
struct ScalarGrid {
  std::array<int, D> size{};                          ///< voxels per axis (each >= 4)
  PointD<D> spacing = PointD<D>::Ones();              ///< > 0
  PointD<D> origin = PointD<D>::Zero();               ///< physical position of voxel 0
  MatrixD<D> direction = MatrixD<D>::Identity();      ///< orthonormal columns
  std::vector<float> values;                          ///< prod(size) values, k0 fastest

  std::size_t voxelCount() const;
  std::size_t linearIndex(const std::array<int, D>& k) const;
  PointD<D> physicalPoint(const std::array<int, D>& k) const;
  /// Continuous index u with physicalPoint(u) = x.
  PointD<D> continuousIndex(const PointD<D>& x) const;

  /// Throws InvalidArgument (naming `subject`) for size < 4 on an axis, spacing <= 0, a
  /// non-orthonormal direction, a value count != prod(size) or a non-finite value.
  void validate(const std::string& subject) const;

  /// Grid with values f(physical point); used for analytic test shapes and generators.
  static ScalarGrid sample(const std::array<int, D>& size, const PointD<D>& spacing,
                           const PointD<D>& origin,
                           const std::function<double(const PointD<D>&)>& f);
};

}  // namespace pssm
