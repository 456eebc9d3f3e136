# tests of daemon/runtime (armap_daemon_runtime): rings on one thread and under two (the stress
# test also runs under -DARMAP_SANITIZER=thread: ctest -L tsan), thread and memory set-up against
# the real kernel, logging in a child process, the notify protocol against fake managers.
armap_test(daemon_spsc_ring_test SOURCES spsc_ring_test.cpp DEPS armap_daemon_runtime LABELS daemon)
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
# odometry, with allocations counted per datagram.
armap_test(daemon_pipeline_stage_test SOURCES pipeline_stage_test.cpp
  DEPS armap_daemon_stages armap_sim_scan armap_test_support armap_test_counting_allocator LABELS daemon TIMEOUT 600)
armap_test(daemon_recorder_stage_test SOURCES recorder_stage_test.cpp
  DEPS armap_daemon_stages armap_test_support LABELS daemon)
armap_test(daemon_guidance_test SOURCES guidance_test.cpp DEPS armap_daemon_stages LABELS daemon)
