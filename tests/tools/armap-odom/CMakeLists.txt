# armap-odom end to end on simulated bundles (accuracy, determinism, bad inputs, corridor rings).
foreach(test_name IN ITEMS odom_e2e odom_corridor)
  armap_test(test_tools_${test_name} SOURCES ${test_name}_test.cpp odom_run.cpp
    DEPS armap_eval armap_io armap_test_support nlohmann_json::nlohmann_json TIMEOUT 1500 LABELS e2e)
  target_compile_definitions(test_tools_${test_name} PRIVATE
    ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>" ARMAP_ODOM_EXE="$<TARGET_FILE:armap-odom>")
  add_dependencies(test_tools_${test_name} armap-sim armap-odom)
endforeach()
# armap-odom's output folder: the map, the completion mark, a full disk (tmpfs), armap-eval's refusal.
armap_test(test_tools_odom_output SOURCES odom_output_e2e_test.cpp
  DEPS armap_io armap_test_support nlohmann_json::nlohmann_json TIMEOUT 600 LABELS e2e)
target_compile_definitions(test_tools_odom_output PRIVATE
  ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>" ARMAP_ODOM_EXE="$<TARGET_FILE:armap-odom>"
  ARMAP_EVAL_EXE="$<TARGET_FILE:armap-eval>")
add_dependencies(test_tools_odom_output armap-sim armap-odom armap-eval)
# armap-odom's command line: options, usage errors, progress in a log.
armap_tool_test(test_tools_odom_cli SOURCES odom_cli_test.cpp)
