#pragma once
// Thread-count control. Results never depend on the thread count: parallel loops write
// into per-item slots and reductions are done in a fixed order afterwards.

namespace pssm {

/// The largest thread count ParticleSSM accepts (`--threads`): OpenMP's runtime crashes when
/// asked for tens of thousands of threads, and no machine it runs on has more cores than this.
constexpr int kMaxThreadCount = 1024;

/// Set the number of OpenMP threads used by ParticleSSM (n <= 0: all cores). Throws InvalidArgument when n > kMaxThreadCount.
void setThreadCount(int n);
/// Number of threads parallel regions will use.
int threadCount();
/// Number of hardware cores seen by OpenMP.
int hardwareThreads();

}  // namespace pssm
