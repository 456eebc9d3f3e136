# End-to-end tests of the command-line tools, run as a user would run them, one folder per tool
# (tests/tools/<tool>/); common/ holds the policy every tool shares.
# Tests that span several tools stay here.
# The readers' tails, warnings and refusals as the tools print them (bundles from armap-sim).
armap_test(test_tools_readers SOURCES readers_tools_test.cpp DEPS armap_bundle armap_test_support TIMEOUT 900 LABELS e2e)
target_compile_definitions(test_tools_readers PRIVATE
  ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>" ARMAP_BUNDLE_EXE="$<TARGET_FILE:armap-bundle>"
  ARMAP_DECODE_EXE="$<TARGET_FILE:armap-decode>" ARMAP_ODOM_EXE="$<TARGET_FILE:armap-odom>"
  ARMAP_EMULATOR_EXE="$<TARGET_FILE:armap-mti3-emulator>")
add_dependencies(test_tools_readers armap-sim armap-bundle armap-decode armap-odom armap-mti3-emulator)

# armap_tool_test(NAME SOURCES ... [DEPS ...] [TIMEOUT S] [RUN_WITH COMMAND...]): a test that runs
# the tools; their paths reach it as ARMAP_<TOOL>_EXE (tool_test.hpp) and they are built before it.
function(armap_tool_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;RUN_WITH" ${ARGN})
  set(ARMAP_TOOL_TARGETS armap-sim armap-bundle armap-decode armap-mti3-emulator armap-odom armap-eval armap-features
    armap-replay armap-map)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  armap_test(${name} SOURCES ${ARG_SOURCES} DEPS armap_test_support nlohmann_json::nlohmann_json ${ARG_DEPS}
             TIMEOUT ${ARG_TIMEOUT} LABELS e2e RUN_WITH ${ARG_RUN_WITH})
  foreach(tool IN LISTS ARMAP_TOOL_TARGETS)
    string(TOUPPER "${tool}" macro)
    string(REPLACE "-" "_" macro "${macro}")
    target_compile_definitions(${name} PRIVATE ${macro}_EXE="$<TARGET_FILE:${tool}>")
  endforeach()
  add_dependencies(${name} ${ARMAP_TOOL_TARGETS})
endfunction()

foreach(_armap_dir common armap-sim armap-bundle armap-decode armap-mti3-emulator armap-features armap-eval armap-map armap-pad armap-replay install)
  add_subdirectory(${_armap_dir})
endforeach()
