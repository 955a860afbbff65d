if(NOT TARGET pssmOptimize)
  return()
endif()
pssm_add_gtest(NAME OptimizeUnitTests
  SOURCES SurfaceEntropyTest.cxx ShapeSpaceTermsTest.cxx OptimizeParametersTest.cxx ConsensusSplitTest.cxx
          CoverageTest.cxx SurfaceAlignmentTest.cxx ExtensionPointsTest.cxx RunSummaryJsonTest.cxx
          CorrespondenceFeaturesTest.cxx
  LIBS ParticleSSM::Optimize nlohmann_json::nlohmann_json
  LABEL unit)
# RunSummaryJsonTest calls the summary writer, an internal of Optimize (src/RunOutputs.h).
target_include_directories(OptimizeUnitTests PRIVATE ${PROJECT_SOURCE_DIR}/Libs/Optimize/src
                                                   ${PROJECT_SOURCE_DIR}/Testing/Common)

# Regression and mixed-effects shape models (issue 11): fixtures in Testing/data/mixed-effects.
pssm_add_gtest(NAME OptimizeTimeModelTests
  SOURCES TimeShapeModelsTest.cxx
  LIBS ParticleSSM::Optimize
  LABEL unit)

add_library(pssmOptimizeTestSupport STATIC OptimizeTestSupport.cxx)
target_link_libraries(pssmOptimizeTestSupport PUBLIC ParticleSSM::Optimize ParticleSSM::IO ParticleSSM::ImageIO ParticleSSM::Statistics)
pssm_link_itk(pssmOptimizeTestSupport)
pssm_target_warnings(pssmOptimizeTestSupport)

pssm_add_gtest(NAME OptimizeIntegrationTests
  SOURCES OptimizeRunTest.cxx FixedParticlesTest.cxx StepControlTest.cxx ScaleInvarianceTest.cxx
  LIBS pssmOptimizeTestSupport nlohmann_json::nlohmann_json
  LABEL integration)

pssm_add_gtest(NAME OptimizeReferenceTests
  SOURCES ReferenceCasesTest.cxx CohortTest.cxx
  LIBS pssmOptimizeTestSupport
  LABEL slow)

# The reference optimizer's side-by-side anchor (Testing/data/anchor-ellipsoids, issue 9): its
# params.xml unchanged, ~1-3 min per run.
pssm_add_gtest(NAME OptimizeAnchorTests
  SOURCES AnchorEllipsoidsTest.cxx
  LIBS pssmOptimizeTestSupport ParticleSSM::Statistics
  LABEL slow)

# pssm-optimize with the time models (issue 11): known slope on growing spheres, files, resume.
pssm_add_gtest(NAME OptimizeTimeModelRunTests
  SOURCES TimeModelRunTest.cxx
  LIBS pssmOptimizeTestSupport nlohmann_json::nlohmann_json
  LABEL integration)

# pssm-permute (issue 11): re-optimizing permutation tests, shards, merge, resume, MPI.
pssm_add_gtest(NAME OptimizePermuteTests
  SOURCES PermuteToolTest.cxx
  LIBS pssmOptimizeTestSupport nlohmann_json::nlohmann_json
  LABEL integration)
if(PSSM_PERMUTE_MPI)
  target_compile_definitions(OptimizePermuteTests PRIVATE PSSM_PERMUTE_MPI=1)
endif()

# pssm-optimize on mesh domains (issue 12): the reference hemisphere, mesh vs image cohort, mixed
# image/mesh shapes, threads and resume, bad meshes.
if(TARGET pssmMeshTestShapes)
  pssm_add_gtest(NAME OptimizeMeshTests
    SOURCES MeshDomainRunTest.cxx
    LIBS pssmOptimizeTestSupport pssmMeshTestShapes ParticleSSM::MeshIO
    LABEL integration)
  # Geodesic interactions (issue 12 item 2): mesh and image domains, a thin slot, threads, resume.
  pssm_add_gtest(NAME OptimizeGeodesicTests
    SOURCES GeodesicRunTest.cxx
    LIBS pssmOptimizeTestSupport pssmMeshTestShapes ParticleSSM::MeshIO
    LABEL integration)
endif()

# Surface normals (issue 12 item 3): sphere maps, Karcher mean, attribute and log-map features
# against finite differences on DT and mesh domains, the block-sum term; and a run with the
# normal entropy on and off (docs/algorithms/normal-entropy.md).
if(TARGET pssmMeshTestShapes)
  pssm_add_gtest(NAME OptimizeNormalTests
    SOURCES NormalEntropyTest.cxx
    LIBS ParticleSSM::Optimize ParticleSSM::Mesh pssmMeshTestShapes
    LABEL unit)
endif()
pssm_add_gtest(NAME OptimizeNormalRunTests
  SOURCES NormalEntropyRunTest.cxx
  LIBS pssmOptimizeTestSupport
  LABEL integration)

# Geodesic distance-to-landmark and per-vertex scalar features (issue 13): values and Jacobians on
# spheres, the landmark / .fea readers, label, count, snap and component checks of the set-up
# (an internal of Optimize: src/SurfaceFeatureSetup.h).
if(TARGET pssmMeshTestShapes)
  pssm_add_gtest(NAME OptimizeLandmarkTests
    SOURCES LandmarkFeatureTest.cxx
    LIBS pssmOptimizeTestSupport ParticleSSM::Mesh ParticleSSM::MeshIO pssmMeshTestShapes
    LABEL unit)
  target_include_directories(OptimizeLandmarkTests PRIVATE ${PROJECT_SOURCE_DIR}/Libs/Optimize/src)
endif()
if(TARGET pssmMeshTestShapes)
  pssm_add_gtest(NAME OptimizeLandmarkRunTests
    SOURCES LandmarkRunTest.cxx
    LIBS pssmOptimizeTestSupport pssmMeshTestShapes ParticleSSM::MeshIO
    LABEL integration)
endif()
