pssm_add_gtest(NAME AlignmentTests
  SOURCES ProcrustesTest.cxx
  LIBS ParticleSSM::Alignment
  LABEL unit)
