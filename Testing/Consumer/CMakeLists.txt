# Installs this build tree to a temporary prefix, builds Examples/Consumer against it with
# find_package(ParticleSSM REQUIRED COMPONENTS IO) and runs it.
# With PSSM_SANITIZE the installed libraries are instrumented: the consumer must be built with
# the same sanitizers, or it runs without their runtime and crashes.
set(_consumer_flags "")
if(PSSM_SANITIZE)
  set(_consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
add_test(NAME consumer.install-build-run
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER}
                 "-DCONSUMER_FLAGS=${_consumer_flags}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install-and-consume.cmake)
set_tests_properties(consumer.install-build-run PROPERTIES LABELS integration TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "consumer test passed")
