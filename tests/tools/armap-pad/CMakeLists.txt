# armap-pad: its views as units; the tool against dds_fake_daemon in a network namespace.
armap_test(test_pad_view SOURCES pad_view_test.cpp DEPS armap_pad_view LABELS dds)
armap_dds_test(test_pad_tool SOURCES pad_tool_test.cpp DEPS armap_test_support nlohmann_json::nlohmann_json
  TIMEOUT 300)
target_include_directories(test_pad_tool PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon ${PROJECT_SOURCE_DIR}/tests/tools)
target_compile_definitions(test_pad_tool PRIVATE ARMAP_PAD_EXE="$<TARGET_FILE:armap-pad>"
  DDS_FAKE_DAEMON_EXE="$<TARGET_FILE:dds_fake_daemon>")
add_dependencies(test_pad_tool armap-pad dds_fake_daemon)
