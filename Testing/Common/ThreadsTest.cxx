#include "pssm/Common/Threads.h"

#include <omp.h>

#include <gtest/gtest.h>

#include "pssm/Common/Exceptions.h"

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

TEST(Threads, CountAboveTheLimitIsRefusedAndLeavesTheCountAsItWas) {
  setThreadCount(2);
  EXPECT_THROW(setThreadCount(kMaxThreadCount + 1), InvalidArgument);
  EXPECT_THROW(setThreadCount(100000), InvalidArgument);
  EXPECT_EQ(threadCount(), 2);
  setThreadCount(0);
}

}  // namespace pssm
