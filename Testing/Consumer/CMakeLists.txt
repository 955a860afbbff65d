# Installs this build tree to a temporary prefix, builds Examples/Consumer against it with
# find_package(ParticleSSM REQUIRED COMPONENTS IO) and runs it.
add_test(NAME consumer.install-build-run
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install-and-consume.cmake)
set_tests_properties(consumer.install-build-run PROPERTIES LABELS integration TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "consumer test passed")
