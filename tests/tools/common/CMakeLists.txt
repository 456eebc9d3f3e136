# tools/common: numeric options and the progress reporter as units; the policy across every tool.
armap_test(test_tools_number_options SOURCES number_options_test.cpp DEPS armap_tool_common)
armap_test(test_tools_progress SOURCES progress_test.cpp DEPS armap_tool_common)
armap_tool_test(test_tools_cli_policy SOURCES cli_policy_test.cpp)
armap_test(test_tools_build_version SOURCES build_version_test.cpp DEPS armap_test_support)
target_compile_definitions(test_tools_build_version PRIVATE ARMAP_CMAKE_COMMAND="${CMAKE_COMMAND}"
  ARMAP_WRITE_BUILD_VERSION="${PROJECT_SOURCE_DIR}/cmake/write_build_version.cmake")
