# armap_daemon_stages: armapd's threads, one stage each (receive, IMU, time server + camera,
# pipeline, recorder, DDS), the rings and health counters between them. No algorithm here: the
# stages wire drivers/ to core/ (docs/daemon.md).
armap_library(armap_daemon_stages
  SOURCES
    src/daemon_rings.cpp
    src/lidar_receive_stage.cpp
    src/imu_stage.cpp
    src/time_server_stage.cpp
    src/pipeline_stage.cpp
    src/mount_solve_thread.cpp
    src/recorder_stage.cpp
    src/health_snapshot.cpp
    src/guidance.cpp
    src/pose_history.cpp
    src/dds_stage.cpp
  DEPS armap_daemon_runtime armap_daemon_dds armap_drivers_bundle_input armap_drivers_camera armap_odometry
       armap_bundle)
