#pragma once
// Conversion between the TriangleMesh value type and vtkPolyData, shared by mesh IO and by the
// components that run VTK filters on meshes (grooming). This header includes VTK: include it
// only in .cxx files of targets that link VTK.
#include <string>

#include <vtkSmartPointer.h>

#include "pssm/Common/TriangleMesh.h"

class vtkPolyData;

namespace pssm {

/// Points (double), triangles and every point-data array of `mesh`. Throws InvalidArgument when
/// an array's row count differs from the vertex count.
vtkSmartPointer<vtkPolyData> toVtkPolyData(const TriangleMesh& mesh);

/// Triangulates `polyData` (polygons only; vertices and lines are dropped). With
/// `withPointData`, named point-data arrays with one tuple per point are carried over.
TriangleMesh fromVtkPolyData(vtkPolyData* polyData, bool withPointData = true);

/// Polydata as stored (no triangulation) from .vtk (legacy), .vtp, .ply, .stl or .obj, by extension.
/// Throws IOError naming the file for an unknown extension or an unreadable file.
vtkSmartPointer<vtkPolyData> readVtkPolyData(const std::string& path);
/// Writes .vtk (legacy binary), .vtp, .ply, .stl or .obj by extension, atomically (temporary name,
/// then rename). Throws IOError naming the file.
void writeVtkPolyData(const std::string& path, vtkPolyData* polyData);

}  // namespace pssm
