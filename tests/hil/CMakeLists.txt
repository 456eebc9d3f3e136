# HIL tests (label `hil`): armap-replay, armapd and armap-pad as real processes in a private
# network namespace with pseudo-terminals of their own (tests/daemon/run_in_netns.sh --private-pts),
# on simulated bundles.
set(_hil_env "ARMAP_BINARY_DIR=${PROJECT_BINARY_DIR};ARMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
function(armap_hil_test name script)
  add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh --private-pts /usr/bin/python3
           ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "hil;e2e" TIMEOUT 900 ENVIRONMENT "${_hil_env}")
endfunction()

armap_hil_test(hil_replay_loop replay_loop_test.py 1 4)
armap_hil_test(hil_daemon_lifecycle daemon_lifecycle_test.py)
armap_hil_test(hil_pad pad_test.py)
armap_hil_test(hil_notify notify_test.py)
# The disk is a tmpfs mounted in a mount namespace of the test's own.
add_test(NAME hil_full_disk COMMAND ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh --private-pts unshare -m --propagation private
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.py)
set_tests_properties(hil_full_disk PROPERTIES LABELS "hil;e2e" TIMEOUT 900 ENVIRONMENT "${_hil_env}")
armap_hil_test(hil_pad_session pad_session_test.py)
# A real slow disk: a loop device in the test's own mount namespace, blkio-throttled (77: skipped
# where the kernel has neither).
add_test(NAME hil_slow_disk COMMAND ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh --private-pts unshare -m --propagation private
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/slow_disk_test.py)
set_tests_properties(hil_slow_disk PROPERTIES LABELS "hil;e2e" TIMEOUT 900 ENVIRONMENT "${_hil_env}" SKIP_RETURN_CODE 77)
# armap-replay --press-captures: every recorded capture request pressed over DDS, the recording
# gets the bundle's captures (ids, TSTs, image bytes).
armap_hil_test(hil_press_captures press_captures_test.py)
# Field faults injected through the replay (issue 12), one ctest case per kind: the daemon runs on,
# the pad shows the fault with its reason within 1 s of it being detectable and clears it, and the
# recording holds every byte that reached the host (tests/hil/fault_injection_test.py, docs/faults.md).
foreach(_fault lidar_loss lidar_reorder lidar_duplicate lidar_corrupt_magic lidar_corrupt_tail lidar_corrupt_random
        lidar_foreign lidar_silent lidar_clock_step lidar_unsynced imu_garbage imu_bad_checksum imu_unplug imu_mute
        imu_reboot pps_loss pulse_loss pps_stop can_gone lens_fail capture_timeout no_fired)
  armap_hil_test(hil_fault_${_fault} fault_injection_test.py ${_fault})
endforeach()
# systemd's watchdog in practice: the pipeline thread frozen (ptrace), the keep-alives stop, the
# watchdog kills the daemon, the restart recovers the bundle.
armap_hil_test(hil_watchdog watchdog_test.py)
# SIGKILL while the recorder is inside fsync (on a slow disk, so that it is), three times: each next
# start recovers the bundle (77: skipped where the kernel has no loop devices or blkio throttle).
add_test(NAME hil_fsync_kill COMMAND ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh --private-pts unshare -m --propagation private
         /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fsync_kill_test.py)
set_tests_properties(hil_fsync_kill PROPERTIES LABELS "hil;e2e" TIMEOUT 900 ENVIRONMENT "${_hil_env}" SKIP_RETURN_CODE 77)
