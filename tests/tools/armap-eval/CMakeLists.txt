# armap-eval end to end: figures against evo's definitions, usage errors, refusing partial runs.
armap_test(test_eval_tool SOURCES eval_tool_test.cpp
  DEPS armap_eval armap_io armap_test_support nlohmann_json::nlohmann_json LABELS e2e)
target_compile_definitions(test_eval_tool PRIVATE ARMAP_EVAL_EXE="$<TARGET_FILE:armap-eval>")
add_dependencies(test_eval_tool armap-eval)
target_include_directories(test_eval_tool PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/eval)  # trajectory_fixtures.hpp
# armap-eval map and BUNDLE DIR on a synthetic room corner with known figures.
armap_test(test_eval_map_tool SOURCES map_tool_test.cpp
  DEPS armap_eval armap_io armap_config armap_mapping armap_test_support nlohmann_json::nlohmann_json PNG::PNG LABELS e2e)
target_compile_definitions(test_eval_map_tool PRIVATE ARMAP_EVAL_EXE="$<TARGET_FILE:armap-eval>")
add_dependencies(test_eval_map_tool armap-eval)
target_include_directories(test_eval_map_tool PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/eval)  # trajectory_fixtures.hpp
