file(GLOB PSSM_GENERATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Generate
  SOURCES ${PSSM_GENERATE_SOURCES}
  PUBLIC_DEPS ParticleSSM::IO
  PRIVATE_DEPS ParticleSSM::Statistics ParticleSSM::ImageIO ParticleSSM::MeshIO)
# ITK (image writing) and VTK (marching cubes) stay private to this component.
pssm_link_itk(pssmGenerate)
pssm_link_vtk(pssmGenerate)
