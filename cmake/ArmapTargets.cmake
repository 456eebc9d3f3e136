# Helpers so every layer declares its libraries, tools and tests the same way.

# armap_library(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# A static library whose public headers live in <dir>/include.
function(armap_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE armap_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# armap_tool(NAME SOURCES ... DEPS ...): an executable front end, on the command-line policy of
# armap_tool_common (tools/common), installed into bin/.
function(armap_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE armap_warnings armap_tool_common ${ARG_DEPS})
  # Every tool in <build>/tools/, wherever it is declared, so scripts find them in one place.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# armap_test(NAME SOURCES ... DEPS ... [LABELS ...] [RUN_WITH COMMAND...]): one GTest binary per
# test file, as in ouster-sdk and small_gicp. ARMAP_SOURCE_DIR and ARMAP_SHARED_DATA reach the tests
# through the environment so data paths are never compiled in. RUN_WITH puts a wrapper in front of
# the binary (the replay's network tests run inside a namespace a script makes).
function(armap_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS;RUN_WITH" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE armap_warnings GTest::gtest GTest::gtest_main ${ARG_DEPS})
  add_test(NAME ${name} COMMAND ${ARG_RUN_WITH} $<TARGET_FILE:${name}>)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES
    TIMEOUT ${ARG_TIMEOUT}
    LABELS "${ARG_LABELS}"
    ENVIRONMENT "ARMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR};ARMAP_SHARED_DATA=${ARMAP_SHARED_DATA};ARMAP_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# Real third-party data lives beside the checkout in ../shared and is never copied in.
get_filename_component(_armap_default_shared "${CMAKE_CURRENT_LIST_DIR}/../../shared/data/real" ABSOLUTE)
set(ARMAP_SHARED_DATA "${_armap_default_shared}" CACHE PATH "Folder with the real sensor data (shared/data/real)")
