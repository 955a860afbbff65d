# Helpers shared by every component, application and test directory.

# Warnings for ParticleSSM's own code only (third-party headers are included as SYSTEM).
function(pssm_target_warnings tgt)
  target_compile_options(${tgt} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  if(PSSM_WERROR)
    target_compile_options(${tgt} PRIVATE -Werror)
  endif()
  if(PSSM_SANITIZE)
    target_compile_options(${tgt} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${tgt} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# pssm_add_component(NAME <C> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Builds library pssm<C> with alias ParticleSSM::<C>; headers in include/pssm/<C>/.
function(pssm_add_component)
  cmake_parse_arguments(A "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(tgt pssm${A_NAME})
  add_library(${tgt} ${A_SOURCES})
  add_library(ParticleSSM::${A_NAME} ALIAS ${tgt})
  # INSTALL_RPATH per target: GNUInstallDirs' CMAKE_INSTALL_LIBDIR is known here (it is not yet
  # where the top level sets CMAKE_INSTALL_RPATH), so installed libraries find each other.
  set_target_properties(${tgt} PROPERTIES EXPORT_NAME ${A_NAME} OUTPUT_NAME pssm${A_NAME}
                        INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  target_include_directories(${tgt} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${tgt} PUBLIC ${A_PUBLIC_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  pssm_target_warnings(${tgt})
  install(TARGETS ${tgt} EXPORT ParticleSSMTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# ITK without ITK_USE_FILE: include dirs as SYSTEM, libraries PRIVATE.
function(pssm_link_itk tgt)
  target_include_directories(${tgt} SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  target_link_libraries(${tgt} PRIVATE ${ITK_LIBRARIES})
endfunction()

function(pssm_link_vtk tgt)
  target_link_libraries(${tgt} PRIVATE ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS ${tgt} MODULES ${VTK_LIBRARIES})
endfunction()

# pssm_add_tool(NAME pssm-x SOURCES main.cxx LIBS ...)
function(pssm_add_tool)
  cmake_parse_arguments(A "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_LIBS})
  pssm_target_warnings(${A_NAME})
  set_target_properties(${A_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
                        INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS ${A_NAME} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# pssm_add_gtest(NAME <exe> SOURCES ... LIBS ... [LABEL unit|integration|slow])
# One label per executable: put slow tests in their own executable.
function(pssm_add_gtest)
  cmake_parse_arguments(A "" "NAME;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT A_LABEL)
    set(A_LABEL unit)
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${A_NAME} PRIVATE
    PSSM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PSSM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/Testing/data/reference"
    PSSM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    PSSM_TOOL_DIR="${PROJECT_BINARY_DIR}/bin")
  pssm_target_warnings(${A_NAME})
  gtest_discover_tests(${A_NAME} PROPERTIES LABELS ${A_LABEL} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
