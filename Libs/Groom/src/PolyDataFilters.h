#pragma once
// Internal: VTK filters shared by the surface (3D) and outline (2D) code.
#include <vtkSmartPointer.h>

class vtkPolyData;

namespace pssm::groom {

/// vtkWindowedSincPolyDataFilter with ParticleSSM's settings (normalized coordinates, no boundary or
/// feature-edge smoothing, non-manifold smoothing on); works on triangles and on polylines.
vtkSmartPointer<vtkPolyData> windowedSincSmoothing(vtkPolyData* input, int iterations, double passband);

}  // namespace pssm::groom
