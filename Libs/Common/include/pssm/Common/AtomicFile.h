#pragma once
// Outputs are never left half-written: write to a temporary name beside the target, then
// rename over it. If the writer throws, the temporary is removed and the target untouched.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace pssm {

/// Write `path` atomically through `writer`, which receives an open text/binary stream.
/// Throws IOError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary = false);

/// For writers that need a file name (ITK, VTK): call `writer(tmpPath)`, then rename to `path`.
/// The temporary keeps the target's extension so format detection by extension still works.
void writeViaTemporary(const std::string& path, const std::function<void(const std::string& tmp)>& writer);

/// Temporary sibling name used by the two functions above ("dir/.name.tmp<pid>.ext"). The name
/// is registered for removal on SIGINT/SIGTERM/SIGHUP (installTemporaryCleanup) until
/// forgetTemporary(name) is called once it has been renamed into place or removed.
std::string temporarySibling(const std::string& path);
/// Unregisters a name from temporarySibling (it no longer needs removing on a signal).
void forgetTemporary(const std::string& tmp);
/// Installs handlers for SIGINT, SIGTERM and SIGHUP that unlink every registered temporary and
/// then die of the same signal (default action). Every tool calls it at start-up (ToolMain).
void installTemporaryCleanup();

/// Throws InvalidArgument if `output` names the same file as `input` (after normalisation).
void ensureNotOverwritingInput(const std::string& output, const std::string& input);

/// A file a run reads or writes, with what names it in messages ("tag <inputs>", "--report").
struct FileRole {
  std::string path;
  std::string role;
};

/// The check every tool runs on its outputs before any work (docs/conventions.md): throws
/// InvalidArgument naming both when an output resolves to an input (the same path once symbolic
/// links and "..", "." are resolved, or the same inode: a hard link), or two outputs to the same
/// file; and naming the output when it exists but is not a regular file (a directory, a device
/// node, a FIFO), which renaming a temporary over it would replace. Empty paths are skipped.
void ensureOutputsSafe(const std::vector<FileRole>& outputs, const std::vector<FileRole>& inputs);

/// For a run that owns an output directory (writes files of its own naming into it and its
/// subfolders): throws InvalidArgument when `dir` exists and is not a directory, or when an input
/// lies inside it.
void ensureOutputDirectorySafe(const FileRole& dir, const std::vector<FileRole>& inputs);

}  // namespace pssm
