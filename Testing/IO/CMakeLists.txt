# Unit tests of the IO component (synthetic data made in the tests).
pssm_add_gtest(NAME pssmIOTests
  SOURCES ParametersTest.cxx ParticleFileTest.cxx ImageIOTest.cxx MeshIOTest.cxx
  LIBS ParticleSSM::IO
  LABEL unit)
target_include_directories(pssmIOTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Common)

# The reference system's real files in Testing/data/reference (parameter files, meshes, particles, images).
pssm_add_gtest(NAME pssmIODataTests
  SOURCES ReferenceXmlTest.cxx ReferenceDataTest.cxx
  LIBS ParticleSSM::IO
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
