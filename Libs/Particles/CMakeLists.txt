file(GLOB PSSM_PARTICLES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Particles
  SOURCES ${PSSM_PARTICLES_SOURCES}
  PUBLIC_DEPS ParticleSSM::Common ParticleSSM::Alignment
  PRIVATE_DEPS ParticleSSM::IO ParticleSSM::ImageIO ParticleSSM::Mesh ParticleSSM::MeshIO)
# ITK only inside the implicit-surface domain's .cxx (image reading, B-spline decomposition);
# Mesh and MeshIO only inside the mesh domain's .cxx (its header holds a pointer to them).
pssm_link_itk(pssmParticles)
