#pragma once
// Outputs are never left half-written: write to a temporary name beside the target, then
// rename over it. If the writer throws, the temporary is removed and the target untouched.
#include <functional>
#include <ostream>
#include <string>

namespace pssm {

/// Write `path` atomically through `writer`, which receives an open text/binary stream.
/// Throws IOError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary = false);

/// For writers that need a file name (ITK, VTK): call `writer(tmpPath)`, then rename to `path`.
/// The temporary keeps the target's extension so format detection by extension still works.
void writeViaTemporary(const std::string& path, const std::function<void(const std::string& tmp)>& writer);

/// Temporary sibling name used by the two functions above ("dir/.name.tmp<pid>.ext").
std::string temporarySibling(const std::string& path);

/// Throws IOError if `output` names the same file as any of `inputs` (after normalisation).
void ensureNotOverwritingInput(const std::string& output, const std::string& input);

}  // namespace pssm
