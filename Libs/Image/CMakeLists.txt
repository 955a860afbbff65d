file(GLOB PSSM_IMAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Image
  SOURCES ${PSSM_IMAGE_SOURCES}
  PUBLIC_DEPS ParticleSSM::IO)
pssm_link_itk(pssmImage)
