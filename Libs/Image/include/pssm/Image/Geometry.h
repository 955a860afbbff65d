#pragma once
// Image grids and resampling. A grid is origin, spacing, size and direction (columns = axes in
// physical space), exactly as ITK defines index -> physical: x = origin + direction * (spacing .* index).
#include <array>
#include <cstddef>

#include "pssm/IO/ImageIO.h"

namespace pssm {

template <unsigned D>
using PhysVec = std::array<double, D>;

template <unsigned D>
struct ImageGrid {
  PhysVec<D> origin{};
  PhysVec<D> spacing = filled(1.0);
  std::array<std::size_t, D> size{};
  std::array<double, D * D> direction = identity();  ///< row-major D x D

  /// Physical point of a (continuous) index.
  PhysVec<D> physical(const PhysVec<D>& index) const {
    PhysVec<D> p = origin;
    for (unsigned r = 0; r < D; ++r)
      for (unsigned c = 0; c < D; ++c) p[r] += direction[r * D + c] * spacing[c] * index[c];
    return p;
  }
  bool identityDirection(double tol = 1e-9) const;
  /// Same spacing, identity directions, and every voxel centre of this grid is a voxel centre of
  /// `other`'s (infinite) lattice: resampling between them is an exact copy.
  bool latticeAligned(const ImageGrid& other, double tol = 1e-6) const;
  bool operator==(const ImageGrid& o) const;

  static PhysVec<D> filled(double v) {
    PhysVec<D> a;
    a.fill(v);
    return a;
  }
  static std::array<double, D * D> identity() {
    std::array<double, D * D> a{};
    for (unsigned d = 0; d < D; ++d) a[d * D + d] = 1.0;
    return a;
  }
};

template <unsigned D>
ImageGrid<D> gridOf(const FloatImage<D>* image);

/// Identity-direction grid of spacing `spacing` (same on every axis) whose lattice passes through
/// the physical origin and which covers every voxel centre of `input`.
template <unsigned D>
ImageGrid<D> isotropicCoveringGrid(const ImageGrid<D>& input, double spacing);

enum class Interpolation { Nearest, Linear };

/// Resample onto `grid`. Points outside the input take `outsideValue`, or the nearest voxel's value
/// when `extrapolateNearest` (used for level sets, whose padding must keep its sign).
template <unsigned D>
typename FloatImage<D>::Pointer resample(const FloatImage<D>* image, const ImageGrid<D>& grid, Interpolation interp,
                                         bool extrapolateNearest, float outsideValue = 0.0f);

/// Binary-aware resampling: antialias, resample the level set linearly, threshold at its zero
/// crossing. Output is 0/1 on `grid`.
template <unsigned D>
typename FloatImage<D>::Pointer resampleBinary(const FloatImage<D>* binary, const ImageGrid<D>& grid,
                                               int antialiasIterations, double antialiasMaxRms);

/// Pad every side by `voxels`: binaries with 0, level sets by repeating the edge voxel.
template <unsigned D>
typename FloatImage<D>::Pointer padImage(const FloatImage<D>* image, unsigned voxels, bool replicateEdge);

/// Mirror about the plane through the physical origin perpendicular to `axis` (identity direction
/// required). The result J satisfies J(x) = I(R x), R = diag(.., -1 at axis, ..).
template <unsigned D>
typename FloatImage<D>::Pointer reflectAboutOrigin(const FloatImage<D>* image, unsigned axis);

/// Physical bounding box of the voxel centres with value < level (binaries: pass a level set).
/// Returns false when no voxel qualifies.
template <unsigned D>
bool boundingBoxBelow(const FloatImage<D>* image, float level, PhysVec<D>& lo,
                      PhysVec<D>& hi);

/// Centre of mass (physical) of the voxels with value < level, each weighted equally.
template <unsigned D>
bool centerOfMassBelow(const FloatImage<D>* image, float level, PhysVec<D>& com);

}  // namespace pssm

namespace pssm {

/// Resample onto `grid` through an affine map: output voxel at physical x takes the input's value at
/// A x + t, `outputToInput` = [A t; 0 1] row-major 4x4 (in 2D A is its upper-left 2x2 block and t the
/// first two entries of its last column). Linear interpolation; outside points take the nearest
/// voxel's value when `extrapolateNearest`, else `outsideValue`.
template <unsigned D>
typename FloatImage<D>::Pointer resampleAffine(const FloatImage<D>* image, const ImageGrid<D>& grid,
                                               const std::array<double, 16>& outputToInput, bool extrapolateNearest,
                                               float outsideValue = 0.0f);

}  // namespace pssm
