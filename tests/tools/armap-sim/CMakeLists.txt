# armap-sim's command line, exit statuses, --json and progress; the library's progress reports.
armap_tool_test(test_tools_sim_cli SOURCES sim_cli_test.cpp TIMEOUT 600)
armap_test(test_tools_sim_progress SOURCES sim_progress_test.cpp DEPS armap_sim_scan armap_test_support)
