if(TARGET pssmOptimize)
  pssm_add_tool(NAME pssm-initialize SOURCES main.cxx LIBS ParticleSSM::Optimize pssmToolSupport)
  target_include_directories(pssm-initialize PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../pssm-optimize)
endif()
