armap_library(armap_bundle
  SOURCES
    src/append_file.cpp
    src/manifest.cpp
    src/captures_log.cpp
    src/bundle_writer.cpp
    src/imu_pulse_pairing.cpp
    src/bundle_reader.cpp
  DEPS armap_core armap_io armap_config nlohmann_json::nlohmann_json)
