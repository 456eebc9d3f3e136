# armap_drivers_bundle_input: a capture bundle read through the real drivers as the typed, TST-stamped
# samples the odometry consumes (scans per lidar, IMU samples in the base frame, captures).
armap_library(armap_drivers_bundle_input
  SOURCES src/pulse_tst_table.cpp src/bundle_sensor_reader.cpp src/pcap_scan_reader.cpp
  DEPS armap_bundle armap_clock armap_drivers_robosense armap_drivers_xsens armap_drivers_timeserver)
