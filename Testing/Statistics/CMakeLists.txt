if(NOT TARGET pssmStatistics)
  return()
endif()
pssm_add_gtest(NAME StatisticsTests
  SOURCES DistributionsTest.cxx RandomTest.cxx PCATest.cxx HotellingTest.cxx GroupTestsTest.cxx
          ParallelAnalysisTest.cxx RegressionTest.cxx ModeRegressionTest.cxx
  LIBS ParticleSSM::Statistics
  LABEL unit)
pssm_add_gtest(NAME StatisticsSlowTests
  SOURCES PermutationNullTest.cxx
  LIBS ParticleSSM::Statistics
  LABEL slow)
