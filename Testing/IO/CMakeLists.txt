# Unit tests of the IO, ImageIO and MeshIO components (synthetic data made in the tests), one
# executable each: pssmIOTests builds and links without ITK or VTK.
pssm_add_gtest(NAME pssmIOTests
  SOURCES ParametersTest.cxx ParticleFileTest.cxx
  LIBS ParticleSSM::IO
  LABEL unit)
target_include_directories(pssmIOTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
pssm_add_gtest(NAME pssmImageIOTests
  SOURCES ImageIOTest.cxx
  LIBS ParticleSSM::ImageIO
  LABEL unit)
target_include_directories(pssmImageIOTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
pssm_add_gtest(NAME pssmMeshIOTests
  SOURCES MeshIOTest.cxx
  LIBS ParticleSSM::MeshIO
  LABEL unit)
target_include_directories(pssmMeshIOTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)

# The reference system's real files in Testing/data/reference (parameter files, meshes, particles, images).
pssm_add_gtest(NAME pssmIODataTests
  SOURCES ReferenceXmlTest.cxx ReferenceDataTest.cxx
  LIBS ParticleSSM::IO ParticleSSM::ImageIO ParticleSSM::MeshIO
  LABEL integration)
target_include_directories(pssmIODataTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)

# The command-line frame of the executables (Applications/ToolSupport).
if(TARGET pssmToolSupport)
  pssm_add_gtest(NAME pssmToolSupportTests
    SOURCES ToolMainTest.cxx
    LIBS pssmToolSupport
    LABEL unit)
  target_include_directories(pssmToolSupportTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)
endif()
