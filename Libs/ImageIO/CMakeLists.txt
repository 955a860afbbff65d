# ImageIO: images through ITK (pssm/IO/ImageIO.h). That header exposes itk::Image
# (FloatImage<D>), so this component's users compile against ITK's headers and link ITKCommon
# (and what it needs): PUBLIC inside the build tree; in the installed package
# ParticleSSMConfig.cmake attaches the same when a component that needs ITK is asked for. The
# image IO modules (NRRD, NIfTI, MetaImage) stay PRIVATE.
file(GLOB PSSM_IMAGEIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME ImageIO
  SOURCES ${PSSM_IMAGEIO_SOURCES}
  PUBLIC_DEPS ParticleSSM::Common)
target_include_directories(pssmImageIO SYSTEM PUBLIC "$<BUILD_INTERFACE:${ITK_INCLUDE_DIRS}>")
target_link_libraries(pssmImageIO PUBLIC "$<BUILD_INTERFACE:ITKCommon>" PRIVATE ${ITK_LIBRARIES})
# zlib (private): the gzip integrity check of compressed image data (src/CompressedData.cxx).
target_link_libraries(pssmImageIO PRIVATE ZLIB::ZLIB)
