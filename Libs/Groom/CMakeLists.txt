file(GLOB PSSM_GROOM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Groom
  SOURCES ${PSSM_GROOM_SOURCES}
  PUBLIC_DEPS ParticleSSM::Image ParticleSSM::IO
  PRIVATE_DEPS tinyxml2::tinyxml2)
pssm_link_itk(pssmGroom)
pssm_link_vtk(pssmGroom)
