# IO: parameter tables, the XML parameter reader/writer, particle and transform files. Needs
# Common and TinyXML2 (private) only: no ITK or VTK on its users' compile or link lines. Image
# files are in ImageIO, mesh files in MeshIO.
file(GLOB PSSM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME IO
  SOURCES ${PSSM_IO_SOURCES}
  PUBLIC_DEPS ParticleSSM::Common
  PRIVATE_DEPS tinyxml2::tinyxml2)
