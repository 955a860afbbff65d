#include "pssm/Common/Threads.h"

#include <omp.h>

#include <gtest/gtest.h>

namespace pssm {

namespace {
int threadsInParallelRegion() {
  int n = 0;
#pragma omp parallel
  {
#pragma omp single
    n = omp_get_num_threads();
  }
  return n;
}
}  // namespace

TEST(Threads, ExplicitCountIsUsedByParallelRegions) {
  setThreadCount(1);
  EXPECT_EQ(threadCount(), 1);
  EXPECT_EQ(threadsInParallelRegion(), 1);
  setThreadCount(3);
  EXPECT_EQ(threadCount(), 3);
  EXPECT_EQ(threadsInParallelRegion(), 3);
  setThreadCount(0);
}

TEST(Threads, ZeroOrNegativeMeansAllCores) {
  setThreadCount(0);
  EXPECT_EQ(threadCount(), hardwareThreads());
  EXPECT_EQ(threadsInParallelRegion(), hardwareThreads());
  setThreadCount(-2);
  EXPECT_EQ(threadCount(), hardwareThreads());
  EXPECT_GE(hardwareThreads(), 1);
}

}  // namespace pssm
