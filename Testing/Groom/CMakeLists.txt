pssm_add_gtest(NAME pssmGroomTests SOURCES GroomTest.cxx GroomConfigTest.cxx Groom2DTest.cxx LIBS ParticleSSM::Groom ParticleSSM::MeshIO)
pssm_link_itk(pssmGroomTests)
target_include_directories(pssmGroomTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../Image)

pssm_add_gtest(NAME pssmGroomCliTests SOURCES GroomCliTest.cxx LIBS ParticleSSM::Groom LABEL integration)
pssm_link_itk(pssmGroomCliTests)
target_include_directories(pssmGroomCliTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../Image)
add_dependencies(pssmGroomCliTests pssm-groom)

# The full 30 ellipsoids + 10 tori of the reference data, with the done-when measurements.
pssm_add_gtest(NAME pssmGroomRealDataTests SOURCES GroomRealDataTest.cxx LIBS ParticleSSM::Groom LABEL slow)
pssm_link_itk(pssmGroomRealDataTests)
target_include_directories(pssmGroomRealDataTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../Image)
add_dependencies(pssmGroomRealDataTests pssm-groom)

# End to end from pssm-generate cohorts (when that tool is part of the build).
if(TARGET pssm-generate)
  pssm_add_gtest(NAME pssmGroomGenerateTests SOURCES GroomGenerateTest.cxx LIBS ParticleSSM::Groom ParticleSSM::MeshIO LABEL integration)
  pssm_link_itk(pssmGroomGenerateTests)
  target_include_directories(pssmGroomGenerateTests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../Image)
  add_dependencies(pssmGroomGenerateTests pssm-groom pssm-generate)
endif()
