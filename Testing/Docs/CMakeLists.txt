# The generated parameter reference must match the parameter tables (no second copy of a default).
add_test(NAME ParameterDocsUpToDate
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check-param-docs.sh ${PROJECT_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/docs/parameters)
set_tests_properties(ParameterDocsUpToDate PROPERTIES LABELS unit)
