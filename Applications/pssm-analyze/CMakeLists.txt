pssm_add_tool(NAME pssm-analyze SOURCES main.cxx LIBS pssmToolSupport ParticleSSM::Analyze ParticleSSM::MeshIO)
