if(NOT TARGET pssmAnalyze)
  return()
endif()
pssm_add_gtest(NAME AnalyzeTests
  SOURCES EvaluationTest.cxx
  LIBS ParticleSSM::Analyze
  LABEL unit)
