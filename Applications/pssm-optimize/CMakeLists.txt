if(TARGET pssmOptimize)
  pssm_add_tool(NAME pssm-optimize SOURCES main.cxx LIBS ParticleSSM::Optimize pssmToolSupport)
endif()
