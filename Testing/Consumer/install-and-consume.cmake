# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DLIBDIR=lib -DGENERATOR=Ninja -DCXX=c++ -P install-and-consume.cmake
# 1. cmake --install BUILD_DIR into WORK_DIR/prefix; check the package files are there
# 2. every installed executable runs (--version) from the prefix: install RPATHs are right
# 3. Examples/Consumer configures, builds and runs against the prefix
# 4. asking for a component that does not exist fails at find_package
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR LIBDIR GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install-and-consume.cmake: -D${v}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/run)

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/pssm/Common/Exceptions.h include/pssm/Common/Version.h include/pssm/IO/ParticleFile.h
          ${LIBDIR}/cmake/ParticleSSM/ParticleSSMConfig.cmake
          ${LIBDIR}/cmake/ParticleSSM/ParticleSSMConfigVersion.cmake
          ${LIBDIR}/cmake/ParticleSSM/ParticleSSMTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed package lacks ${f}")
  endif()
endforeach()
file(GLOB libs ${prefix}/${LIBDIR}/libpssmIO* ${prefix}/${LIBDIR}/libpssmCommon*)
list(LENGTH libs nlibs)
if(nlibs LESS 2)
  message(FATAL_ERROR "installed package lacks libpssmCommon/libpssmIO in ${prefix}/${LIBDIR}")
endif()

file(GLOB tools ${prefix}/bin/pssm-*)
foreach(t IN LISTS tools)
  run("installed ${t} --version" ${t} --version)
  if(NOT run_output MATCHES "ParticleSSM")
    message(FATAL_ERROR "${t} --version printed: ${run_output}")
  endif()
endforeach()
list(LENGTH tools ntools)
message(STATUS "installed executables that run from the prefix: ${ntools}")

run("configuring Examples/Consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/Examples/Consumer -B ${WORK_DIR}/build
    -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix})
run("building Examples/Consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("running the consumer" ${WORK_DIR}/build/consumer ${WORK_DIR}/run)
if(NOT run_output MATCHES "particles read back identically")
  message(FATAL_ERROR "consumer printed: ${run_output}")
endif()
message(STATUS "${run_output}")

# A missing component must be refused by the package config.
file(WRITE ${WORK_DIR}/missing/CMakeLists.txt
     "cmake_minimum_required(VERSION 3.22)\nproject(m LANGUAGES CXX)\n"
     "find_package(ParticleSSM REQUIRED COMPONENTS IO NoSuchComponent)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${WORK_DIR}/missing -B ${WORK_DIR}/missing/build -G ${GENERATOR}
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "NoSuchComponent")
  message(FATAL_ERROR "find_package accepted a missing component:\n${out}\n${err}")
endif()

file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "consumer test passed")
