#include "pssm/Common/Threads.h"

#include <omp.h>

#include <string>

#include "pssm/Common/Exceptions.h"

namespace pssm {

static int g_threads = 0;

void setThreadCount(int n) {
  if (n > kMaxThreadCount)
    throw InvalidArgument("thread count " + std::to_string(n) + " is above the limit of " + std::to_string(kMaxThreadCount));
  g_threads = n > 0 ? n : omp_get_num_procs();
  omp_set_num_threads(g_threads);
}

int threadCount() { return g_threads > 0 ? g_threads : omp_get_max_threads(); }

int hardwareThreads() { return omp_get_num_procs(); }

}  // namespace pssm
