#pragma once
// Mesh IO through VTK (legacy .vtk, .vtp, .ply, .stl, .obj) plus ParticleSSM's own .off reader
// and writer, into the TriangleMesh value type. Point-data arrays are carried through where the
// format can hold them (.vtk, .vtp). Polygons with more than 3 vertices are triangulated.
#include <string>

#include "pssm/Common/TriangleMesh.h"

namespace pssm {

/// Throws IOError naming the file when missing/unreadable, ParseError (file:line) for a
/// malformed .off, InvalidArgument for a mesh with no triangles or non-finite coordinates.
TriangleMesh readMesh(const std::string& path);
/// Format from the extension; written atomically.
void writeMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace pssm
