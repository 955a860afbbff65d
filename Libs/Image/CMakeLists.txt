file(GLOB PSSM_IMAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Image
  SOURCES ${PSSM_IMAGE_SOURCES}
  PUBLIC_DEPS ParticleSSM::ImageIO)
# The public headers take and return FloatImage<D> (itk::Image, through ImageIO); the filters
# used in src/ are PRIVATE.
pssm_link_itk(pssmImage)
