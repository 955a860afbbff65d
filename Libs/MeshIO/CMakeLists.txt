# MeshIO: meshes through VTK into the TriangleMesh value type (pssm/IO/MeshIO.h, no VTK type in
# it), so VTK is PRIVATE. pssm/IO/VtkMesh.h (TriangleMesh <-> vtkPolyData) is the one header
# with VTK types: it is for targets that link VTK themselves (Groom).
file(GLOB PSSM_MESHIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
pssm_add_component(NAME MeshIO
  SOURCES ${PSSM_MESHIO_SOURCES}
  PUBLIC_DEPS ParticleSSM::Common
  PRIVATE_DEPS ParticleSSM::IO)
pssm_link_vtk(pssmMeshIO)
