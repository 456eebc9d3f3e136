# Every command in the docs runs (or names the test that runs it): tests/docs/doc_commands_test.py.
add_test(NAME test_doc_commands
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands_test.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(test_doc_commands PROPERTIES LABELS "e2e;docs" TIMEOUT 1800
  ENVIRONMENT "ARMAP_SHARED_DATA=${ARMAP_SHARED_DATA}")
