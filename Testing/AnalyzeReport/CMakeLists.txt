# Tests of reconstruction, plots, rendering and the HTML report (Libs/Analyze).
if(NOT TARGET pssmAnalyze)
  return()
endif()
pssm_add_gtest(NAME AnalyzeReportTests
  SOURCES ReconstructionTest.cxx PlotTest.cxx RenderTest.cxx ReportTest.cxx ReportTestData.cxx AnalysisJsonTest.cxx
  LIBS ParticleSSM::Analyze ParticleSSM::IO ParticleSSM::MeshIO tinyxml2::tinyxml2 nlohmann_json::nlohmann_json
  LABEL unit)
target_include_directories(AnalyzeReportTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)

# Writes the synthetic report for the browser check below.
add_executable(pssm-report-fixture ReportFixtureMain.cxx ReportTestData.cxx)
target_link_libraries(pssm-report-fixture PRIVATE ParticleSSM::Analyze)
pssm_target_warnings(pssm-report-fixture)

# The report loads in headless Chromium without errors and every resource it references exists.
add_test(NAME AnalyzeReport.chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ReportChromiumCheck.sh
          --generate $<TARGET_FILE:pssm-report-fixture> ${CMAKE_CURRENT_BINARY_DIR}/chromium-check)
set_tests_properties(AnalyzeReport.chromium PROPERTIES LABELS integration TIMEOUT 180)

# The same check on a real report: pssm-analyze on the reference system's 15 ellipsoid particle files.
if(TARGET pssm-analyze)
  add_test(NAME AnalyzeReport.chromium_ellipsoid_particles
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ReportChromiumCheck.sh --analyze $<TARGET_FILE:pssm-analyze>
            ${PROJECT_SOURCE_DIR}/Testing/data/reference/shapeworks/ellipsoid_particles
            ${CMAKE_CURRENT_BINARY_DIR}/chromium-ellipsoid-particles)
  set_tests_properties(AnalyzeReport.chromium_ellipsoid_particles PROPERTIES LABELS integration TIMEOUT 300)
endif()
