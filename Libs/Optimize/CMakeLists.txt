# Needs the Particles and Alignment components.
if(NOT TARGET pssmParticles OR NOT TARGET pssmAlignment)
  message(STATUS "Optimize: skipped until Particles and Alignment build")
  return()
endif()
file(GLOB PSSM_OPTIMIZE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Optimize
  SOURCES ${PSSM_OPTIMIZE_SOURCES}
  PUBLIC_DEPS ParticleSSM::Particles ParticleSSM::Alignment ParticleSSM::IO ParticleSSM::Common Eigen3::Eigen
              OpenMP::OpenMP_CXX
  PRIVATE_DEPS ParticleSSM::ImageIO ParticleSSM::Statistics ParticleSSM::Groom ParticleSSM::Mesh ParticleSSM::MeshIO
               nlohmann_json::nlohmann_json)
