#pragma once
// Refusing, before allocating, what cannot fit: a reader or a run estimates the bytes it is
// about to allocate from declared sizes (image dimensions, mesh counts, resampled grids) and
// compares them with the memory the machine has available.
#include <cstdint>
#include <string>

namespace pssm {

/// Bytes the kernel reports as available (MemAvailable in /proc/meminfo); 0 when unknown.
/// PSSM_MEMORY_LIMIT (bytes) in the environment, when set, caps it (tests and batch queues).
std::uint64_t availableMemoryBytes();

/// "1.5 GB", "12 MB", "800 bytes": a human-readable size for messages.
std::string formatBytes(double bytes);

/// Throws InvalidArgument "<subject>: needs about <estimate> of memory but <available> is
/// available" when `bytes` (an estimate, may exceed 2^64 as a double) is larger than the memory
/// available. Does nothing when the available memory is unknown.
void ensureMemoryFits(double bytes, const std::string& subject);

}  // namespace pssm
