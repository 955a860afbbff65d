# Tests of Libs/Mesh. Generated surfaces with closed-form geodesics live in MeshShapes.
add_library(pssmMeshTestShapes STATIC MeshShapes.cxx)
target_include_directories(pssmMeshTestShapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pssmMeshTestShapes PUBLIC ParticleSSM::Common)
pssm_target_warnings(pssmMeshTestShapes)

pssm_add_gtest(NAME pssmMeshTests
  SOURCES MeshTopologyTest.cxx MeshFIMTest.cxx GeodesicTableTest.cxx LandmarkDistanceTest.cxx ClosestPointTreeTest.cxx
          SurfaceFieldsTest.cxx
  LIBS ParticleSSM::Mesh pssmMeshTestShapes
  LABEL unit)

# Exact geodesics through CGAL (test-only dependency; header-only, needs GMP/MPFR).
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_library(pssmMeshCgalExact STATIC CgalExact.cxx)
  target_include_directories(pssmMeshCgalExact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pssmMeshCgalExact PUBLIC ParticleSSM::Mesh PRIVATE CGAL::CGAL)
  target_compile_options(pssmMeshCgalExact PRIVATE -w)
endif()
if(CGAL_FOUND)
  pssm_add_gtest(NAME pssmMeshCgalTests
    SOURCES MeshCgalTest.cxx
    LIBS ParticleSSM::Mesh ParticleSSM::MeshIO pssmMeshTestShapes pssmMeshCgalExact
    LABEL integration)
  # Done-when accuracy on the ~40k icosphere and the femur (CGAL exact takes minutes): slow.
  pssm_add_gtest(NAME pssmMeshSlowTests
    SOURCES MeshSlowTest.cxx
    LIBS ParticleSSM::Mesh ParticleSSM::MeshIO pssmMeshTestShapes pssmMeshCgalExact
    LABEL slow)
endif()

# pssm-geodesics command line (exit codes, CSV format, VTK arrays).
pssm_add_gtest(NAME pssmGeodesicsToolTests
  SOURCES GeodesicsToolTest.cxx
  LIBS ParticleSSM::Mesh ParticleSSM::IO ParticleSSM::MeshIO pssmMeshTestShapes
  LABEL integration)
add_dependencies(pssmGeodesicsToolTests pssm-geodesics)
if(TARGET pssm-generate)
  add_dependencies(pssmGeodesicsToolTests pssm-generate)  # the coffee-bean test runs it when present
endif()
