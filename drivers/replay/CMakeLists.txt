# armap_replay: hardware-in-the-loop replay of a capture bundle into a running daemon through its
# real interfaces (UDP from the lidars' addresses, an MTi-3 emulator on a pty, the time server's
# CAN frames and its camera role), on an absolute schedule; the --with-daemon machinery (network
# namespace, the daemon as a child with a notify socket) and the check of the daemon's recording.
armap_library(armap_replay
  SOURCES
    src/replay_speed.cpp
    src/replay_schedule.cpp
    src/lateness_histogram.cpp
    src/camera_timing.cpp
    src/capture_stager.cpp
    src/lidar_routes.cpp
    src/lidar_sender.cpp
    src/imu_stream.cpp
    src/time_server_end.cpp
    src/local_addresses.cpp
    src/network_namespace.cpp
    src/replay_rig.cpp
    src/time_server_queue.cpp
    src/fault_spec.cpp
    src/fault_plan.cpp
    src/sent_log_files.cpp
    src/replay_session.cpp
    src/recording_check.cpp
    src/check_lidar_recording.cpp
    src/check_imu_recording.cpp
    src/check_can_recording.cpp
    src/notify_socket.cpp
    src/daemon_process.cpp
    src/replay_run.cpp
    src/with_daemon.cpp
  DEPS armap_bundle armap_config armap_io armap_drivers_net armap_drivers_robosense armap_drivers_timeserver armap_xsens_emulator)
