# Command-line frame shared by the executables (static, not installed).
add_library(pssmToolSupport STATIC ToolMain.cxx)
target_include_directories(pssmToolSupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pssmToolSupport PUBLIC ParticleSSM::IO CLI11::CLI11)
pssm_target_warnings(pssmToolSupport)
