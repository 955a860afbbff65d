# The time-model experiments (issue 11, docs/experiments/time-models.md) at a reduced size, as a
# slow test that checks the dissertation's conclusions (not its exact numbers).
if(TARGET pssm-permute AND TARGET pssm-analyze AND TARGET pssm-generate AND TARGET pssm-groom)
  add_test(NAME Experiments.TimeModelsReachTheDissertationsConclusions
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/time-models-check.sh ${PROJECT_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/time-models)
  set_tests_properties(Experiments.TimeModelsReachTheDissertationsConclusions PROPERTIES LABELS slow TIMEOUT 7200)
endif()

# The coffee-bean experiment (issue 12, docs/experiments/nonregular.md) at a reduced size: less
# variance outside the two dominant modes with normals + geodesic interactions, none across the slot.
if(TARGET pssm-optimize AND TARGET pssm-analyze AND TARGET pssm-generate AND TARGET pssm-groom)
  add_test(NAME Experiments.CoffeeBeansLeakLessWithNormalsAndGeodesics
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nonregular-check.sh ${PROJECT_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/coffee-beans)
  set_tests_properties(Experiments.CoffeeBeansLeakLessWithNormalsAndGeodesics PROPERTIES LABELS slow TIMEOUT 7200)
endif()

# The landmark coffee-bean experiment (issue 13, docs/experiments/landmarks.md) at a reduced size:
# with geodesic landmark features the mean shape keeps both slots and landmarks and unseen points
# spread less than with positions only.
if(TARGET pssm-optimize AND TARGET pssm-analyze AND TARGET pssm-generate AND TARGET pssm-groom)
  add_test(NAME Experiments.CoffeeBeansLandmarkFeaturesCorrespondBetter
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/landmarks-check.sh ${PROJECT_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_BINARY_DIR}/landmark-beans)
  set_tests_properties(Experiments.CoffeeBeansLandmarkFeaturesCorrespondBetter PROPERTIES LABELS slow TIMEOUT 3600)
endif()
