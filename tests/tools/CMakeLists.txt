# End-to-end tests of the command-line tools, run as a user would run them.
armap_test(test_tools_sim_bundle SOURCES sim_bundle_test.cpp DEPS armap_bundle armap_test_support TIMEOUT 900 LABELS e2e)
target_compile_definitions(test_tools_sim_bundle PRIVATE
  ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>" ARMAP_BUNDLE_EXE="$<TARGET_FILE:armap-bundle>")
