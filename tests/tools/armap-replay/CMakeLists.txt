# armap-replay end to end: the tool against fake_armapd (armapd's contract, with knobs to fail),
# inside a network namespace the test wrapper makes.
add_executable(fake_armapd fake_armapd.cpp)
target_link_libraries(fake_armapd PRIVATE armap_warnings armap_tool_common armap_bundle armap_drivers_net
  armap_drivers_timeserver armap_drivers_camera armap_drivers_xsens)

set(ARMAP_REPLAY_NETNS ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh --addresses "192.168.1.200 192.168.1.201 192.168.1.102")
foreach(_armap_test with_daemon cli)
  armap_tool_test(test_tools_armap_replay_${_armap_test} SOURCES replay_${_armap_test}_test.cpp
    DEPS armap_bundle armap_config armap_sim_scan TIMEOUT 600 RUN_WITH ${ARMAP_REPLAY_NETNS})
  target_compile_definitions(test_tools_armap_replay_${_armap_test} PRIVATE FAKE_ARMAPD_EXE="$<TARGET_FILE:fake_armapd>")
  add_dependencies(test_tools_armap_replay_${_armap_test} fake_armapd)
endforeach()
