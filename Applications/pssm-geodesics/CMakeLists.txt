pssm_add_tool(NAME pssm-geodesics SOURCES main.cxx GeodesicsParameters.cxx GeodesicsRun.cxx
              LIBS pssmToolSupport ParticleSSM::Mesh ParticleSSM::MeshIO)
target_include_directories(pssm-geodesics PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
