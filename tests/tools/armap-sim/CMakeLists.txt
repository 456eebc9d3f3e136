# The bundle armap-sim writes: determinism byte for byte, capinfos/tshark/log2asc, planted violations.
armap_test(test_tools_sim_bundle SOURCES sim_bundle_test.cpp DEPS armap_bundle armap_test_support TIMEOUT 900 LABELS e2e)
target_compile_definitions(test_tools_sim_bundle PRIVATE
  ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>" ARMAP_BUNDLE_EXE="$<TARGET_FILE:armap-bundle>")
# armap-sim's command line, exit statuses, --json and progress; the library's progress reports.
armap_tool_test(test_tools_sim_cli SOURCES sim_cli_test.cpp TIMEOUT 600)
armap_test(test_tools_sim_progress SOURCES sim_progress_test.cpp DEPS armap_sim_scan armap_test_support)
# The lens images: captures.jsonl, lens_poses.json, depth maps against the ground-truth map, bytes per seed.
armap_test(test_tools_sim_images SOURCES sim_images_test.cpp DEPS armap_bundle armap_io armap_config armap_test_support
           nlohmann_json::nlohmann_json TIMEOUT 600 LABELS e2e)
target_compile_definitions(test_tools_sim_images PRIVATE ARMAP_SIM_EXE="$<TARGET_FILE:armap-sim>"
  ARMAP_BUNDLE_EXE="$<TARGET_FILE:armap-bundle>" ARMAP_SOURCE_DIR_FOR_TEST="${PROJECT_SOURCE_DIR}")
add_dependencies(test_tools_sim_images armap-sim armap-bundle)
