file(GLOB PSSM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME IO
  SOURCES ${PSSM_IO_SOURCES}
  PUBLIC_DEPS ParticleSSM::Common
  PRIVATE_DEPS tinyxml2::tinyxml2)
# ImageIO.h exposes ITK image types: consumers of that header need ITK's include paths.
target_include_directories(pssmIO SYSTEM PUBLIC "$<BUILD_INTERFACE:${ITK_INCLUDE_DIRS}>")
target_link_libraries(pssmIO PUBLIC "$<BUILD_INTERFACE:${ITK_LIBRARIES}>")
pssm_link_vtk(pssmIO)
