pssm_add_gtest(NAME pssmCommonTests
  SOURCES ExceptionsTest.cxx LoggerTest.cxx ProgressTest.cxx AtomicFileTest.cxx ThreadsTest.cxx MemoryTest.cxx
  LIBS ParticleSSM::Common
  LABEL unit)
target_include_directories(pssmCommonTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The tools' passive OpenMP wait policy (issue 14): spawns the tools.
pssm_add_gtest(NAME pssmToolWaitPolicyTests
  SOURCES WaitPolicyToolTest.cxx
  LIBS ParticleSSM::Common
  LABEL integration)
foreach(t pssm-optimize pssm-groom pssm-permute)
  if(TARGET ${t})
    add_dependencies(pssmToolWaitPolicyTests ${t})
  endif()
endforeach()
