# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DLIBDIR=lib -DGENERATOR=Ninja -DCXX=c++ -P install-and-consume.cmake
# 1. cmake --install BUILD_DIR into WORK_DIR/prefix; check the package files are there
# 2. every installed executable runs (--version) from the prefix: install RPATHs are right
# 3. the component boundaries as the package config sets them (link-closure/): a consumer of
#    ParticleSSM::IO, ::MeshIO, ... gets no ITK or VTK, one of ::ImageIO, ::Image or ::Groom gets
#    ITK (and no VTK)
# 4. every example in `examples` below configures, builds and runs against the prefix, prints
#    what it should, and its binary names (readelf -d) and loads (ldd) no library it must not;
#    Examples/LibraryOptimize's particles equal pssm-optimize's on the same settings, byte for byte
# 5. asking for a component that does not exist fails at find_package
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR LIBDIR GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install-and-consume.cmake: -D${v}=... is required")
  endif()
endforeach()
find_program(READELF readelf REQUIRED)
find_program(LDD ldd REQUIRED)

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
          include/pssm/IO/ImageIO.h include/pssm/IO/MeshIO.h
          ${LIBDIR}/cmake/ParticleSSM/ParticleSSMConfig.cmake
          ${LIBDIR}/cmake/ParticleSSM/ParticleSSMConfigVersion.cmake
          ${LIBDIR}/cmake/ParticleSSM/ParticleSSMTargets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "installed package lacks ${f}")
  endif()
endforeach()
foreach(c Common IO ImageIO MeshIO)
  file(GLOB lib ${prefix}/${LIBDIR}/libpssm${c}.*)
  if(NOT lib)
    message(FATAL_ERROR "installed package lacks libpssm${c} in ${prefix}/${LIBDIR}")
  endif()
endforeach()

file(GLOB tools ${prefix}/bin/pssm-*)
foreach(t IN LISTS tools)
  run("installed ${t} --version" ${t} --version)
  if(NOT run_output MATCHES "ParticleSSM")
    message(FATAL_ERROR "${t} --version printed: ${run_output}")
  endif()
endforeach()
list(LENGTH tools ntools)
message(STATUS "installed executables that run from the prefix: ${ntools}")

# 3. Component boundaries, read from the imported targets (each in a project of its own, so that
# find_package sees only that component). ITK: the components whose public headers expose
# itk::Image; every other component brings neither ITK nor VTK. Components not built are skipped.
foreach(check IN ITEMS "Common;none" "IO;none" "MeshIO;none" "Mesh;none" "Alignment;none" "Statistics;none"
                       "Particles;none" "Optimize;none" "Analyze;none" "Generate;none"
                       "ImageIO;ITK" "Image;ITK" "Groom;ITK")
  list(GET check 0 component)
  list(GET check 1 expect)
  file(GLOB lib ${prefix}/${LIBDIR}/libpssm${component}.*)
  if(NOT lib)
    continue()
  endif()
  run("link closure of ParticleSSM::${component}" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/Testing/Consumer/link-closure
      -B ${WORK_DIR}/closure-${component} -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
      -DCOMPONENT=${component} -DEXPECT=${expect})
  string(REGEX MATCH "ParticleSSM::${component}: [0-9]+ ITK/VTK entries[^\n]*" line "${run_output}")
  message(STATUS "${line}")
endforeach()

# 4. consume(<Examples/ folder> <executable> <text it must print>
#            <regex no DT_NEEDED entry of the executable may match> <regex no library ldd lists may match>)
# An empty regex checks nothing.
function(consume example exe expect needed_forbidden loaded_forbidden)
  set(build ${WORK_DIR}/build-${example})
  run("configuring Examples/${example}" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/Examples/${example} -B ${build}
      -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
      "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
  run("building Examples/${example}" ${CMAKE_COMMAND} --build ${build})
  file(MAKE_DIRECTORY ${WORK_DIR}/run/${example})
  run("running Examples/${example}" ${build}/${exe} ${WORK_DIR}/run/${example})
  if(NOT run_output MATCHES "${expect}")
    message(FATAL_ERROR "Examples/${example} printed: ${run_output}")
  endif()
  message(STATUS "${run_output}")
  foreach(kind needed loaded)
    if(kind STREQUAL "needed")
      run("readelf -d ${exe}" ${READELF} -d ${build}/${exe})
      string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" entries "${run_output}")
      set(forbidden "${needed_forbidden}")
    else()
      run("ldd ${exe}" ${LDD} ${build}/${exe})
      string(REGEX MATCHALL "[^\n\t ]+ =>" entries "${run_output}")
      set(forbidden "${loaded_forbidden}")
    endif()
    set(bad "")
    foreach(e IN LISTS entries)
      if(NOT forbidden STREQUAL "" AND e MATCHES "${forbidden}")
        list(APPEND bad "${e}")
      endif()
    endforeach()
    list(LENGTH entries n)
    list(LENGTH bad nbad)
    message(STATUS "Examples/${example}: ${exe} ${kind} ${n} libraries, ${nbad} forbidden")
    if(n EQUAL 0)
      message(FATAL_ERROR "Examples/${example}: no ${kind} library found in the output for ${exe}")
    endif()
    if(bad)
      string(REPLACE ";" "\n  " bad "${bad}")
      message(FATAL_ERROR "Examples/${example}: ${exe} ${kind} libraries it must not (${forbidden}):\n  ${bad}")
    endif()
  endforeach()
endfunction()

set(itk_or_vtk "lib(ITK|itk|vtk)")
# Parameter tables, particle and transform files: neither linked to nor loading ITK or VTK.
consume(Consumer consumer "particles read back identically" "${itk_or_vtk}" "${itk_or_vtk}")
# Images and meshes: ITK on the link line (ImageIO's header needs it), VTK only behind MeshIO.
consume(ConsumerImageMesh consumer-image-mesh "image and mesh read back identically" "libvtk" "")
# The optimizer as a library (in-memory domains, the public Schedule): no ITK or VTK linked into
# the program; its particles are byte-identical to pssm-optimize's with the same settings.
consume(LibraryOptimize library-optimize "library-optimize: 4 shapes, 48 particles" "${itk_or_vtk}" "")
set(lo ${WORK_DIR}/run/LibraryOptimize)
run("pssm-optimize on Examples/LibraryOptimize's settings" ${prefix}/bin/pssm-optimize ${lo}/cli/params.xml -q)
foreach(k 0 1 2 3)
  foreach(kind local world)
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${lo}/library/ell${k}_${kind}.particles
                            ${lo}/cli/out/ell${k}_${kind}.particles RESULT_VARIABLE differ)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "Examples/LibraryOptimize: ell${k}_${kind}.particles differs from pssm-optimize's")
    endif()
  endforeach()
endforeach()
message(STATUS "Examples/LibraryOptimize: 8 particle files byte-identical to pssm-optimize's")

# 5. A missing component must be refused by the package config.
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
