armap_library(armap_odometry
  SOURCES
    src/imu_buffer.cpp
    src/gyro_bias_estimator.cpp
    src/motion_filter.cpp
    src/sweep_motion.cpp
    src/sweep_assembler.cpp
    src/lidar_mount_calibration.cpp
    src/lidar_odometry.cpp
    src/odometry_front_end.cpp
    src/odometry_output.cpp
    src/odometry_tally.cpp
    src/tilted_coverage.cpp
    src/decimated_map.cpp
    src/run_summary.cpp
  DEPS armap_core armap_io armap_config armap_features armap_registration
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
