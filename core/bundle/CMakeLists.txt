armap_library(armap_bundle
  SOURCES
    src/append_file.cpp
    src/manifest.cpp
    src/captures_log.cpp
    src/bundle_writer.cpp
    src/imu_pulse_pairing.cpp
    src/bundle_reader.cpp
    src/bundle_recovery.cpp
    src/lidar_addresses.cpp
    src/check/bundle_check.cpp
    src/check/check_can_stream.cpp
    src/check/check_lidar_stream.cpp
    src/check/check_imu_stream.cpp
    src/check/check_captures.cpp
    src/check/check_ground_truth.cpp
  DEPS armap_core armap_io armap_config nlohmann_json::nlohmann_json)
