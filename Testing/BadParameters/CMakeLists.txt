# The bad-parameter corpus.
#  parser/*.xml   : parsed by CorpusTest against a corpus table (ParseError, file:line, message)
#  generate/*.xml : run through pssm-generate (exit 2, file:line and message on stderr, no output)
pssm_add_gtest(NAME pssmBadParameterTests
  SOURCES CorpusTest.cxx
  LIBS ParticleSSM::IO
  LABEL unit)

if(TARGET pssm-generate)
  file(GLOB _generate_corpus CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generate/*.xml)
  foreach(f IN LISTS _generate_corpus)
    get_filename_component(_name ${f} NAME_WE)
    add_test(NAME cli.generate.bad.${_name}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-bad-params.sh $<TARGET_FILE:pssm-generate> ${f}
                     ${CMAKE_CURRENT_BINARY_DIR}/work/${_name}/files)
    set_tests_properties(cli.generate.bad.${_name} PROPERTIES LABELS integration)
  endforeach()
  add_test(NAME cli.generate.valid-control
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-bad-params.sh $<TARGET_FILE:pssm-generate>
                   ${CMAKE_CURRENT_SOURCE_DIR}/generate-valid.xml ${CMAKE_CURRENT_BINARY_DIR}/work/valid/files 0)
  set_tests_properties(cli.generate.valid-control PROPERTIES LABELS integration)
endif()
