#pragma once
// Mesh IO through VTK (legacy .vtk, .vtp, .ply, .stl, .obj) plus ParticleSSM's own .off reader
// and writer, into the TriangleMesh value type. Point-data arrays are carried through where the
// format can hold them (.vtk, .vtp). Polygons with more than 3 vertices are triangulated.
#include <string>

#include "pssm/Common/TriangleMesh.h"

namespace pssm {

/// Throws IOError naming the file when missing/unreadable, ParseError (file:line) for a
/// malformed .off, InvalidArgument for a mesh with no triangles or non-finite coordinates.
/// A .ply is checked by checkMeshFile first (VTK's PLY reader aborts on bad bodies); a mesh
/// whose faces are all degenerate is InvalidArgument. Declared counts the file cannot hold or
/// the machine's memory cannot fit are refused before allocating.
TriangleMesh readMesh(const std::string& path);
/// What --validate runs on a mesh input without keeping it: a .ply's header and body walked
/// (counts against the file, numbers, truncation, face indices), a .off read; other formats only
/// checked to be regular files. Throws as readMesh does.
void checkMeshFile(const std::string& path);
/// Throws InvalidArgument naming `path` when every face of `m` has zero area.
void ensureSomeFaceIsNotDegenerate(const TriangleMesh& m, const std::string& path);
/// Format from the extension; written atomically.
void writeMesh(const std::string& path, const TriangleMesh& mesh);

}  // namespace pssm
