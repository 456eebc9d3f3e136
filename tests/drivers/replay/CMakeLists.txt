# tests of drivers/replay (label `replay`). The ones that send run inside a network namespace made
# for them, with the default rig's addresses on lo (tests/daemon/run_in_netns.sh --addresses): nothing leaves the test.
set(ARMAP_REPLAY_NETNS ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh --addresses "192.168.1.200 192.168.1.201 192.168.1.102")
armap_test(drivers_replay_schedule_test SOURCES replay_schedule_test.cpp DEPS armap_replay LABELS replay)
armap_test(drivers_replay_camera_timing_test SOURCES camera_timing_test.cpp DEPS armap_replay armap_test_support
  LABELS replay)
armap_test(drivers_replay_network_rules_test SOURCES replay_network_rules_test.cpp DEPS armap_replay LABELS replay)
armap_test(drivers_replay_imu_stream_test SOURCES imu_stream_test.cpp DEPS armap_replay armap_test_support
  LABELS replay)
armap_test(drivers_replay_daemon_process_test SOURCES daemon_process_test.cpp DEPS armap_replay armap_test_support
  LABELS replay)
armap_test(drivers_replay_loopback_test SOURCES replay_loopback_test.cpp
  DEPS armap_replay armap_sim_scan armap_test_support LABELS replay TIMEOUT 600 RUN_WITH ${ARMAP_REPLAY_NETNS})
armap_test(drivers_replay_time_server_queue_test SOURCES time_server_queue_test.cpp DEPS armap_replay armap_test_support
  LABELS replay)
target_include_directories(drivers_replay_time_server_queue_test PRIVATE ${PROJECT_SOURCE_DIR}/drivers/replay/src)
armap_test(drivers_replay_fault_plan_test SOURCES fault_plan_test.cpp DEPS armap_replay armap_test_support LABELS replay)
