# Analyze: model evaluation, group statistics, the analysis driver (owner: stats) and surface
# reconstruction, plots and the HTML report (owner: report). Every src/*.cxx is picked up.
file(GLOB PSSM_ANALYZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Analyze
  SOURCES ${PSSM_ANALYZE_SOURCES}
  PUBLIC_DEPS ParticleSSM::Common ParticleSSM::IO ParticleSSM::Alignment ParticleSSM::Statistics
  PRIVATE_DEPS ParticleSSM::MeshIO ParticleSSM::Optimize nlohmann_json::nlohmann_json)
# VTK stays private: no VTK type appears in a public header of this component.
pssm_link_vtk(pssmAnalyze)
