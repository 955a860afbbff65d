pssm_add_gtest(NAME pssmCommonTests
  SOURCES ExceptionsTest.cxx LoggerTest.cxx ProgressTest.cxx AtomicFileTest.cxx ThreadsTest.cxx MemoryTest.cxx
  LIBS ParticleSSM::Common
  LABEL unit)
target_include_directories(pssmCommonTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
