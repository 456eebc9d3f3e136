armap_tool_test(test_tools_decode_cli SOURCES decode_cli_test.cpp)
# armap-decode on the real RS-16 capture and on simulated bundles: every field of every point.
armap_test(test_tools_decode SOURCES decode_tool_test.cpp DEPS armap_drivers_robosense armap_test_support TIMEOUT 600)
target_include_directories(test_tools_decode PRIVATE ${PROJECT_SOURCE_DIR}/tests/drivers/robosense)  # pcap_payloads.hpp
add_dependencies(test_tools_decode armap-decode)
