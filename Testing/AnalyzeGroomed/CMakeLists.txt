# Reconstruction of each subject from its own particles vs its groomed surface, on the output of the
# default pipeline (Examples/default/run.sh, 256 particles; about a minute).
if(NOT TARGET pssmAnalyze OR NOT TARGET pssmMesh)
  return()
endif()
add_executable(pssm-check-groomed-reconstruction GroomedReconstructionCheck.cxx)
target_link_libraries(pssm-check-groomed-reconstruction PRIVATE ParticleSSM::Analyze ParticleSSM::Mesh ParticleSSM::IO ParticleSSM::MeshIO)
pssm_target_warnings(pssm-check-groomed-reconstruction)
add_test(NAME AnalyzeGroomed.ReconstructionWithinHalfVoxel
  COMMAND bash -c "PSSM_PARTICLES=256 PSSM_BIN='${PROJECT_BINARY_DIR}/bin' bash '${PROJECT_SOURCE_DIR}/Examples/default/run.sh' '${CMAKE_CURRENT_BINARY_DIR}/run' >/dev/null && '$<TARGET_FILE:pssm-check-groomed-reconstruction>' '${CMAKE_CURRENT_BINARY_DIR}/run' 1"
)
set_tests_properties(AnalyzeGroomed.ReconstructionWithinHalfVoxel PROPERTIES LABELS integration TIMEOUT 1200)
