#pragma once
// Thread-count control. Results never depend on the thread count: parallel loops write
// into per-item slots and reductions are done in a fixed order afterwards.

namespace pssm {

/// Set the number of OpenMP threads used by ParticleSSM (n <= 0: all cores).
void setThreadCount(int n);
/// Number of threads parallel regions will use.
int threadCount();
/// Number of hardware cores seen by OpenMP.
int hardwareThreads();

}  // namespace pssm
