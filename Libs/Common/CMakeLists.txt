file(GLOB PSSM_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/Version.h.in ${PROJECT_BINARY_DIR}/generated/pssm/Common/Version.h)
install(FILES ${PROJECT_BINARY_DIR}/generated/pssm/Common/Version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pssm/Common)
pssm_add_component(NAME Common
  SOURCES ${PSSM_COMMON_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen OpenMP::OpenMP_CXX)
