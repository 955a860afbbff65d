pssm_add_gtest(NAME ParticlesTests
  SOURCES DomainTest.cxx ConstraintsTest.cxx NeighborhoodTest.cxx ParticleSystemTest.cxx
  LIBS ParticleSSM::Particles ParticleSSM::IO ParticleSSM::ImageIO
  LABEL unit)

# The mesh domain (issue 12) on the generated surfaces of Testing/Mesh (MeshShapes).
if(TARGET pssmMeshTestShapes)
  pssm_add_gtest(NAME MeshDomainTests
    SOURCES MeshDomainTest.cxx GeodesicDomainTest.cxx
    LIBS ParticleSSM::Particles ParticleSSM::Mesh pssmMeshTestShapes
    LABEL unit)
endif()

# Benchmark (not a test): per-particle domain operations and neighbour queries.
if(PSSM_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(ParticlesBenchmark ParticlesBenchmark.cxx)
    target_link_libraries(ParticlesBenchmark PRIVATE ParticleSSM::Particles benchmark::benchmark)
    pssm_target_warnings(ParticlesBenchmark)
  endif()
endif()
