# The reliability corpus (issue 15): bad inputs, limits and unsafe outputs run through the real
# tools. Each cases/<name>.sh is one ctest (reliability.<name>; run-case.sh checks the exit code,
# the message, that nothing is written and that the inputs are byte-identical); the --threads
# bound is checked for every tool.
set(_tools pssm-generate pssm-groom pssm-initialize pssm-optimize pssm-permute pssm-analyze pssm-geodesics)
foreach(t IN LISTS _tools)
  if(NOT TARGET ${t})
    return()
  endif()
endforeach()
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run-case.sh ${PROJECT_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}/Testing/data)
file(GLOB _cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.sh)
foreach(c IN LISTS _cases)
  get_filename_component(_name ${c} NAME_WE)
  if(_name STREQUAL "threads")
    foreach(t IN LISTS _tools)
      add_test(NAME reliability.threads.${t} COMMAND bash ${_run} ${c} ${CMAKE_CURRENT_BINARY_DIR}/work/threads-${t} ${t})
      set_tests_properties(reliability.threads.${t} PROPERTIES LABELS integration)
    endforeach()
  else()
    add_test(NAME reliability.${_name} COMMAND bash ${_run} ${c} ${CMAKE_CURRENT_BINARY_DIR}/work/${_name})
    set_tests_properties(reliability.${_name} PROPERTIES LABELS integration)
  endif()
endforeach()
