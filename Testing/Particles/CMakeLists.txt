pssm_add_gtest(NAME ParticlesTests
  SOURCES DomainTest.cxx ConstraintsTest.cxx NeighborhoodTest.cxx ParticleSystemTest.cxx
  LIBS ParticleSSM::Particles ParticleSSM::IO
  LABEL unit)
