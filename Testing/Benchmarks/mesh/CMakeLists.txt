# pssm-bench-geodesics: MeshFIM vs Dijkstra on the edge graph vs CGAL exact, geodesic table,
# point-to-point interpolation errors. Prints Markdown tables (docs/benchmarks.md).
# Support targets come from Testing/Mesh (resolved at generate time).
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(pssm-bench-geodesics GeodesicsBenchmark.cxx)
  target_link_libraries(pssm-bench-geodesics PRIVATE ParticleSSM::Mesh ParticleSSM::MeshIO pssmMeshTestShapes
                        pssmMeshCgalExact)
  target_compile_definitions(pssm-bench-geodesics PRIVATE PSSM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/Testing/data/reference")
  pssm_target_warnings(pssm-bench-geodesics)
  set_target_properties(pssm-bench-geodesics PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
