file(GLOB PSSM_GROOM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Groom
  SOURCES ${PSSM_GROOM_SOURCES}
  PUBLIC_DEPS ParticleSSM::Image ParticleSSM::IO
  PRIVATE_DEPS ParticleSSM::MeshIO tinyxml2::tinyxml2)
# ITK types in the public headers come through Image (ImageIO); the filters are PRIVATE, and VTK
# (surfaces, outlines) is in src/ only.
pssm_link_itk(pssmGroom)
pssm_link_vtk(pssmGroom)
