# tests of daemon/runtime (armap_daemon_runtime): rings on one thread and under two (the stress
# test also runs under -DARMAP_SANITIZER=thread: ctest -L tsan), thread and memory set-up against
# the real kernel, logging in a child process, the notify protocol against fake managers.
armap_test(daemon_spsc_ring_test SOURCES spsc_ring_test.cpp DEPS armap_daemon_runtime LABELS daemon)
armap_test(daemon_latency_histogram_test SOURCES latency_histogram_test.cpp DEPS armap_daemon_runtime LABELS daemon)
armap_test(daemon_spsc_ring_stress_test SOURCES spsc_ring_stress_test.cpp DEPS armap_daemon_runtime
           LABELS daemon tsan TIMEOUT 120)
armap_test(daemon_monitored_ring_test SOURCES monitored_ring_test.cpp DEPS armap_daemon_runtime LABELS daemon tsan)
armap_test(daemon_thread_setup_test SOURCES thread_setup_test.cpp DEPS armap_daemon_runtime LABELS daemon)
armap_test(daemon_rate_limited_logger_test SOURCES rate_limited_logger_test.cpp DEPS armap_daemon_runtime
           LABELS daemon)
armap_test(daemon_watchdog_gate_test SOURCES watchdog_gate_test.cpp DEPS armap_daemon_runtime LABELS daemon)
armap_test(daemon_sd_notify_test SOURCES sd_notify_test.cpp DEPS armap_daemon_runtime armap_test_support
           LABELS daemon)

# The programs the child-process tests run.
add_executable(daemon_logging_demo logging_demo.cpp)
target_link_libraries(daemon_logging_demo PRIVATE armap_warnings armap_daemon_runtime)
add_executable(daemon_notify_demo notify_demo.cpp)
target_link_libraries(daemon_notify_demo PRIVATE armap_warnings armap_daemon_runtime)

armap_test(daemon_logging_test SOURCES logging_test.cpp DEPS armap_daemon_runtime armap_test_support LABELS daemon)
target_compile_definitions(daemon_logging_test PRIVATE ARMAP_LOGGING_DEMO="$<TARGET_FILE:daemon_logging_demo>")
add_dependencies(daemon_logging_test daemon_logging_demo)

# fake_notify_manager.py (for the lead's armapd tests too) checked on the demo daemon, including
# the runs it must fail.
add_test(NAME daemon_fake_notify_manager_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fake_notify_manager_test.py
          ${CMAKE_CURRENT_SOURCE_DIR}/fake_notify_manager.py $<TARGET_FILE:daemon_notify_demo>)
set_tests_properties(daemon_fake_notify_manager_test PROPERTIES LABELS "daemon" TIMEOUT 180)

# The stages in-process (daemon/stages): the pipeline on a simulated bundle against the offline
# odometry, with allocations counted per datagram. Not in a TSan build: TSan's runtime defines the
# global operator new that the counting allocator replaces (and single-threaded, the test has
# nothing for TSan; scripts/sanitizers.sh runs armapd itself under TSan instead).
if(NOT ARMAP_SANITIZER MATCHES "thread")
  armap_test(daemon_pipeline_stage_test SOURCES pipeline_stage_test.cpp
    DEPS armap_daemon_stages armap_sim_scan armap_test_support armap_test_counting_allocator LABELS daemon TIMEOUT 600)
endif()
armap_test(daemon_recorder_stage_test SOURCES recorder_stage_test.cpp
  DEPS armap_daemon_stages armap_test_support LABELS daemon)
armap_test(daemon_guidance_test SOURCES guidance_test.cpp DEPS armap_daemon_stages LABELS daemon)

# armap_daemon_dds (daemon/dds/README.md). Every test that opens DDS runs in a network namespace
# of its own (run_in_netns.sh): only a loopback, so nothing reaches the LAN and two test runs on
# this shared machine never see each other's daemons.

# armap_dds_test(NAME SOURCES ... [DEPS ...] [TIMEOUT S] [MULTICAST]): armap_test's GTest binary,
# run by ctest through run_in_netns.sh (MULTICAST: with multicast on its loopback). Label "dds".
function(armap_dds_test name)
  cmake_parse_arguments(ARG "MULTICAST" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE armap_warnings GTest::gtest GTest::gtest_main ${ARG_DEPS})
  set(_netns ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh)
  if(ARG_MULTICAST)
    list(APPEND _netns --multicast)
  endif()
  add_test(NAME ${name} COMMAND ${_netns} $<TARGET_FILE:${name}>)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "dds"
    ENVIRONMENT "ARMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR};ARMAP_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# Units without DDS traffic.
armap_test(test_dds_fields SOURCES fields_test.cpp DEPS armap_daemon_dds LABELS dds)
armap_test(test_dds_command_ledger SOURCES command_ledger_test.cpp DEPS armap_daemon_dds LABELS dds)
armap_test(test_dds_security_monitor SOURCES security_monitor_test.cpp DEPS armap_daemon_dds LABELS dds)
# The wrapper and the bridge against Cyclone, in one process.
armap_dds_test(test_dds_wrapper SOURCES dds_wrapper_test.cpp DEPS armap_daemon_dds)
armap_dds_test(test_dds_bridge SOURCES dds_bridge_test.cpp DEPS armap_daemon_dds)

# dds_intruder: a participant that tries what DDS Security must stop (dds_security_test.py).
add_executable(dds_intruder dds_intruder.cpp)
target_link_libraries(dds_intruder PRIVATE armap_warnings armap_daemon_dds armap_tool_common nlohmann_json::nlohmann_json)

# DDS Security against the real armapd (scripts/dds-security/make-certs.sh, the pad, the viewer,
# three intruders), in a network namespace of its own.
add_test(NAME dds_security COMMAND ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh /usr/bin/python3
         ${CMAKE_CURRENT_SOURCE_DIR}/dds_security_test.py)
set_tests_properties(dds_security PROPERTIES LABELS "dds;e2e" TIMEOUT 300
  ENVIRONMENT "ARMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR};ARMAP_BINARY_DIR=${PROJECT_BINARY_DIR}")

# dds_fake_daemon: armapd's DDS side without sensors, for the pad, RTT and interop tests.
add_executable(dds_fake_daemon dds_fake_daemon.cpp fake_rig.cpp)
target_link_libraries(dds_fake_daemon PRIVATE armap_warnings armap_daemon_dds armap_tool_common)
target_include_directories(dds_fake_daemon PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Command -> result round trips between two processes (the figure in daemon/dds/README.md).
armap_dds_test(test_dds_command_rtt SOURCES command_rtt_test.cpp DEPS armap_daemon_dds armap_test_support)
target_include_directories(test_dds_command_rtt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_dds_command_rtt PRIVATE DDS_FAKE_DAEMON_EXE="$<TARGET_FILE:dds_fake_daemon>")
add_dependencies(test_dds_command_rtt dds_fake_daemon)
