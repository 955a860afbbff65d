cmake_minimum_required(VERSION 3.22)
project(ParticleSSM VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Particle-based statistical shape modeling")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
option(PSSM_WERROR "Treat warnings in ParticleSSM's own code as errors" ON)
option(PSSM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PSSM_BUILD_TESTING "Build the tests" ON)
option(PSSM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(PSSM_USE_CCACHE "Use ccache when it is installed" ON)

if(PSSM_USE_CCACHE)
  find_program(PSSM_CCACHE ccache)
  if(PSSM_CCACHE)
    set(CMAKE_C_COMPILER_LAUNCHER ${PSSM_CCACHE})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${PSSM_CCACHE})
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(PSSMHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tinyxml2 QUIET CONFIG)
if(NOT TARGET tinyxml2::tinyxml2)
  find_path(TINYXML2_INCLUDE_DIR tinyxml2.h REQUIRED)
  find_library(TINYXML2_LIBRARY tinyxml2 REQUIRED)
  add_library(tinyxml2::tinyxml2 UNKNOWN IMPORTED)
  set_target_properties(tinyxml2::tinyxml2 PROPERTIES IMPORTED_LOCATION ${TINYXML2_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${TINYXML2_INCLUDE_DIR})
endif()
find_package(CLI11 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
# Header-only; used in .cxx files only (JSON outputs and the tests that read them back).
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(ITK 5 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONRRD ITKIONIFTI ITKIOMeta
             ITKImageGrid ITKImageFilterBase ITKThresholding ITKAntiAlias ITKDistanceMap ITKSmoothing
             ITKConnectedComponents ITKLabelMap ITKImageStatistics ITKBinaryMathematicalMorphology
             ITKImageIntensity ITKLevelSets ITKImageGradient ITKImageFeature ITKTransform ITKRegionGrowing)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonTransforms IOLegacy IOXML IOPLY
             IOGeometry FiltersCore FiltersGeneral FiltersModeling FiltersSources FiltersGeometry
             IOImage FiltersPoints)

if(PSSM_BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Components in dependency order (never upward).
set(PSSM_COMPONENTS Common IO ImageIO MeshIO Image Mesh Alignment Statistics Groom Particles Optimize Analyze Generate)
set(PSSM_BUILT_COMPONENTS "")
foreach(c IN LISTS PSSM_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Libs/${c}/CMakeLists.txt)
    add_subdirectory(Libs/${c})
    list(APPEND PSSM_BUILT_COMPONENTS ${c})
  endif()
endforeach()

file(GLOB _apps LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/Applications/*)
foreach(a IN LISTS _apps)
  if(EXISTS ${a}/CMakeLists.txt)
    add_subdirectory(${a})
  endif()
endforeach()

if(PSSM_BUILD_TESTING)
  add_subdirectory(Testing)
endif()
if(PSSM_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Testing/Benchmarks/CMakeLists.txt)
  find_package(benchmark QUIET)
endif()

# ---- package config -------------------------------------------------------------------------
set(PSSM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ParticleSSM)
install(EXPORT ParticleSSMTargets NAMESPACE ParticleSSM:: DESTINATION ${PSSM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/ParticleSSMConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ParticleSSMConfig.cmake INSTALL_DESTINATION ${PSSM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ParticleSSMConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ParticleSSMConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ParticleSSMConfigVersion.cmake
        DESTINATION ${PSSM_INSTALL_CMAKEDIR})
