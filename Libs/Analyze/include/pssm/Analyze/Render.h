#pragma once
// A small headless software renderer for report pictures: orthographic projection, z-buffer,
// per-pixel Lambert shading (two-sided, so open surfaces read well), optional per-vertex scalar
// colouring through a diverging blue-white-red map, supersampled anti-aliasing. VTK's OpenGL
// rendering needs a display, so pictures are rasterised here and written as PNG via VTK.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pssm/Common/TriangleMesh.h"

namespace pssm {

/// Camera orientation: rows of `rotation` are the camera's x (right), y (up) and z (towards the
/// viewer) axes in world coordinates; the camera looks along -z.
struct RenderView {
  std::string name;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// The world region shown: `center` maps to the image centre, a sphere of radius `halfExtent`
/// around it fits the shorter image side (less the margin). Share one framing between pictures
/// that should be compared (mean and mode samples).
struct RenderFraming {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double halfExtent = 1.0;
};

/// Values mapped to colours: lo -> blue, (lo+hi)/2 -> white, hi -> red. For a magnitude use
/// lo = -max so that 0 is white.
struct ColourRange {
  double lo = -1.0;
  double hi = 1.0;
};

struct RenderOptions {
  int width = 360;                  ///< output pixels
  int height = 360;                 ///< output pixels
  int supersample = 3;              ///< samples per pixel along each axis (anti-aliasing), >= 1
  double margin = 0.06;             ///< fraction of the half side left empty around the framing sphere
  double ambient = 0.28;            ///< shading = ambient + (1 - ambient) * |n . light|
  Eigen::Vector3d light{0.35, 0.45, 1.0};  ///< camera-space direction towards the light
  Eigen::Vector3d surfaceColour{0.80, 0.78, 0.72};  ///< used without per-vertex values
  Eigen::Vector3d background{1.0, 1.0, 1.0};
};

/// An 8-bit RGB picture, row 0 at the top.
struct RenderedImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
  double coveredPixels = 0.0;     ///< pixels covered by the surface (fractional from supersampling)
};

/// Diverging colour for t in [-1, 1] (clamped): blue (-1) - white (0) - red (+1), in [0,1]^3.
Eigen::Vector3d divergingColour(double t);

/// Three views along the principal axes of `mesh`'s vertices: "front" looks along the axis of
/// least spread (largest silhouette), "side" along the middle one, "top" along the largest one.
/// Signs are fixed so the result is deterministic.
std::vector<RenderView> principalViews(const TriangleMesh& mesh);

/// Framing that holds all `meshes` (bounding-sphere centre of the first mesh's centroid; radius the
/// largest vertex distance over all meshes).
RenderFraming framingFor(const std::vector<const TriangleMesh*>& meshes);

/// Rasterise `mesh`. `vertexValues` (empty or one value per vertex) colours through `range`.
/// Throws InvalidArgument for bad sizes or options.
RenderedImage renderMesh(const TriangleMesh& mesh, const Eigen::VectorXd& vertexValues, const ColourRange& range,
                         const RenderView& view, const RenderFraming& framing, const RenderOptions& options);

/// Writes `image` as PNG (atomically). Throws IOError naming the path on failure.
void writePng(const std::string& path, const RenderedImage& image);

}  // namespace pssm
