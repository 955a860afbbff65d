pssm_add_tool(NAME pssm-generate SOURCES main.cxx LIBS pssmToolSupport ParticleSSM::Generate)
