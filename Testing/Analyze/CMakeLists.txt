if(NOT TARGET pssmAnalyze)
  return()
endif()
pssm_add_gtest(NAME AnalyzeTests
  SOURCES EvaluationTest.cxx GroupStatisticsTest.cxx AnalyzeParametersTest.cxx CorrespondenceErrorTest.cxx
          TimeTrendTest.cxx
  LIBS ParticleSSM::Analyze ParticleSSM::Optimize nlohmann_json::nlohmann_json
  LABEL unit)
pssm_add_gtest(NAME AnalyzeCliTests
  SOURCES AnalyzeCliTest.cxx
  LIBS ParticleSSM::IO nlohmann_json::nlohmann_json
  LABEL integration)
if(TARGET pssm-analyze)
  add_dependencies(AnalyzeCliTests pssm-analyze)
endif()
