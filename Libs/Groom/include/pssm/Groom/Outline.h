#pragma once
// Outlines of 2D shapes: the closed polylines bounding a shape in a 2D image, the 2D analogue of a
// surface mesh (VTK inside Outline.cxx only).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pssm/Common/Types.h"
#include "pssm/IO/ImageIO.h"

namespace pssm::groom {

using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct Outline {
  Points2 V;  ///< points, physical coordinates
  /// Closed loops, each the ordered indices of its points (the last one joins the first). Every loop
  /// has the interior on its left: outer boundaries run counter-clockwise, boundaries of holes clockwise.
  std::vector<std::vector<int>> loops;

  int numPoints() const { return static_cast<int>(V.rows()); }
};

/// Marching squares on the `isovalue` crossing of a negative-inside image: one point per grid edge
/// whose ends lie on different sides (linear interpolation), saddle cells decided by the cell's mean.
/// Points are physical (spacing, origin and direction honoured) and loops are oriented as above.
/// The image is treated as surrounded by outside, so every loop is closed; a shape touching the
/// border is closed half a pixel beyond it. Throws InvalidArgument when there is no crossing.
Outline extractOutline(const FloatImage2* image, double isovalue);
/// Total length of all loops.
double outlineLength(const Outline& outline);
/// Signed enclosed area: positive for the orientation above (holes subtract).
double enclosedArea(const Outline& outline);
/// The loops resampled at equal arc-length steps, about `targetPoints` points in all shared in
/// proportion to the loops' lengths (at least 3 per loop); no-op when targetPoints <= 0 or the
/// outline is already smaller.
Outline resampleOutline(const Outline& outline, int targetPoints);
/// Windowed-sinc smoothing of every loop (vtkWindowedSincPolyDataFilter on the closed polylines).
Outline smoothOutline(const Outline& outline, int iterations, double passband);

/// Written as VTK polydata (.vtk legacy binary or .vtp): points (x, y, 0), one polyline cell per
/// loop with its first point repeated at the end (closed). Atomic (temporary name, then rename).
void writeOutline(const std::string& path, const Outline& outline);
/// Reads what writeOutline writes; throws IOError (missing, unreadable) or InvalidArgument (no
/// lines, an open polyline, non-finite points) naming the file.
Outline readOutline(const std::string& path);

/// 2D ICP: centroids matched first, then closest points on the target's polylines (not only its
/// vertices, so the sampling does not bias the result) and the best rotation (and scale with
/// `similarity`) in closed form, repeated up to `iterations` times or until the points move less
/// than 1e-6 on average. Uses at most `landmarks` source points (evenly strided). The result maps
/// `source` onto `target`, as a 4x4 matrix acting on [x y 0 1] (a proper rotation: never a mirror).
Matrix4 icpTransform2D(const Outline& source, const Outline& target, bool similarity, int iterations, int landmarks);

}  // namespace pssm::groom
