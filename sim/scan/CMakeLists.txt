armap_library(armap_sim_scan
  SOURCES src/scan_simulation.cpp src/session_imu.cpp src/true_rig.cpp src/hit_voxels.cpp src/capture_camera.cpp
  DEPS armap_sim_world armap_sim_sensors armap_sim_camera armap_bundle armap_io armap_config)
target_compile_definitions(armap_sim_scan PRIVATE
  ARMAP_VERSION_STRING="${PROJECT_VERSION}")
