#pragma once
// Private to MeshIO: the structural check of a PLY file run before VTK's reader sees it.
#include <string>

namespace pssm::detail {

/// Walks the header and the whole body of a PLY file (ASCII or binary) without building the
/// mesh: declared counts against the file's size, every ASCII value a number of its declared
/// type, list lengths and face vertex indices in range, no truncation; an estimate of the memory
/// the declared counts need against the available memory. Throws ParseError (file, and line for
/// ASCII and header problems), IOError (truncated binary body) or InvalidArgument (memory).
void checkPlyFile(const std::string& path);

}  // namespace pssm::detail
