#pragma once
// Surfaces of groomed images (VTK inside, TriangleMesh outside).
#include "pssm/Common/TriangleMesh.h"
#include "pssm/Common/Types.h"
#include "pssm/IO/ImageIO.h"

namespace pssm::groom {

/// Marching cubes (vtkFlyingEdges3D) on the `isovalue` crossing; vertices in physical coordinates
/// (spacing, origin and direction honoured), faces oriented outward for a negative-inside image.
/// Throws InvalidArgument when the level set has no crossing.
TriangleMesh extractSurface(const FloatImage3* image, double isovalue);
/// Windowed-sinc smoothing (vtkWindowedSincPolyDataFilter).
TriangleMesh smoothSurface(const TriangleMesh& mesh, int iterations, double passband);
/// Quadric decimation to about `targetVertices` vertices (no-op if the mesh is already smaller).
TriangleMesh decimateSurface(const TriangleMesh& mesh, int targetVertices);
/// Decimation that never changes the topology (vtkDecimatePro with PreserveTopology, no
/// splitting): it may stop above the target where a collapse would weld or tear the surface.
TriangleMesh decimateSurfaceKeepingTopology(const TriangleMesh& mesh, int targetVertices);
/// Signed volume enclosed by a closed mesh (positive when faces point outward).
double enclosedVolume(const TriangleMesh& mesh);

/// ICP (vtkIterativeClosestPointTransform, centroids matched first): the transform taking `source`
/// onto `target`, rigid or similarity.
Matrix4 icpTransform(const TriangleMesh& source, const TriangleMesh& target, bool similarity, int iterations,
                     int landmarks);
/// Symmetric mean closest-vertex distance between two vertex sets, each first moved to its centroid.
double centredChamferDistance(const TriangleMesh& a, const TriangleMesh& b);

}  // namespace pssm::groom
