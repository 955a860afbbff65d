pssm_add_gtest(NAME pssmImageTests SOURCES ImageTest.cxx LIBS ParticleSSM::Image)
pssm_link_itk(pssmImageTests)
