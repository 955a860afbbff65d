// The memory estimate check (issue 15): refuse, before allocating, what cannot fit.
#include "pssm/Common/Memory.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "pssm/Common/Exceptions.h"

namespace pssm {

TEST(Memory, AvailableMemoryIsReadFromTheKernel) {
  ::unsetenv("PSSM_MEMORY_LIMIT");
  EXPECT_GT(availableMemoryBytes(), std::uint64_t(1) << 20);  // /proc/meminfo's MemAvailable
}

TEST(Memory, EnvironmentCapsTheAvailableMemory) {
  ::setenv("PSSM_MEMORY_LIMIT", "1048576", 1);
  EXPECT_EQ(availableMemoryBytes(), 1048576u);
  EXPECT_NO_THROW(ensureMemoryFits(1048576, "x"));
  try {
    ensureMemoryFits(3.5 * 1048576, "tag <size>: a grid of 10x10x10 voxels");
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()),
              "tag <size>: a grid of 10x10x10 voxels: needs about 3.5 MB of memory but 1.0 MB is available");
  }
  ::setenv("PSSM_MEMORY_LIMIT", "not-a-number", 1);  // ignored
  EXPECT_GT(availableMemoryBytes(), 1048576u);
  ::unsetenv("PSSM_MEMORY_LIMIT");
}

TEST(Memory, EstimatesBeyondAnyMachineAreRefused) {
  EXPECT_THROW(ensureMemoryFits(1e30, "x"), InvalidArgument);
  EXPECT_EQ(formatBytes(800), "800 bytes");
  EXPECT_EQ(formatBytes(1536), "1.5 KB");
  EXPECT_EQ(formatBytes(24e9), "22.4 GB");
}

}  // namespace pssm
