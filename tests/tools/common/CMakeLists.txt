# tools/common: numeric options and the progress reporter as units; the policy across every tool.
armap_test(test_tools_number_options SOURCES number_options_test.cpp DEPS armap_tool_common)
armap_test(test_tools_progress SOURCES progress_test.cpp DEPS armap_tool_common)
armap_tool_test(test_tools_cli_policy SOURCES cli_policy_test.cpp)
