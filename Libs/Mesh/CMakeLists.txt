# Mesh: adjacency, validation/repair, the MeshFIM eikonal solver, sparse geodesic tables and
# landmark/curve distance features. Depends on Common and Eigen only; does no file IO.
file(GLOB PSSM_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME Mesh
  SOURCES ${PSSM_MESH_SOURCES}
  PUBLIC_DEPS ParticleSSM::Common)
