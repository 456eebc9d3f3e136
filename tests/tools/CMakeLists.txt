# End-to-end tests of the command-line tools, run as a user would run them.
armap_test(test_tools_sim_bundle SOURCES sim_bundle_test.cpp DEPS armap_bundle armap_test_support TIMEOUT 900 LABELS e2e)
target_compile_definitions(test_tools_sim_bundle PRIVATE
  ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>" ARMAP_BUNDLE_EXE="$<TARGET_FILE:armap-bundle>")
# The readers' tails, warnings and refusals as the tools print them (bundles from armap-sim).
armap_test(test_tools_readers SOURCES readers_tools_test.cpp DEPS armap_bundle armap_test_support TIMEOUT 900 LABELS e2e)
target_compile_definitions(test_tools_readers PRIVATE
  ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>" ARMAP_BUNDLE_EXE="$<TARGET_FILE:armap-bundle>"
  ARMAP_DECODE_EXE="$<TARGET_FILE:armap-decode>" ARMAP_ODOM_EXE="$<TARGET_FILE:armap-odom>"
  ARMAP_EMULATOR_EXE="$<TARGET_FILE:armap-mti3-emulator>")
add_dependencies(test_tools_readers armap-sim armap-bundle armap-decode armap-odom armap-mti3-emulator)
