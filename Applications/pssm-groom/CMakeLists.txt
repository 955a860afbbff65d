pssm_add_tool(NAME pssm-groom SOURCES main.cxx LIBS ParticleSSM::Groom pssmToolSupport)
