# armap_drivers_bundle_input: a capture bundle (or one lidar's pcap) read through the real drivers as
# the typed, TST-stamped samples the odometry consumes (scans per lidar, IMU samples in the base
# frame, captures), and the one router from lidar datagrams to the RS-16 decoders.
armap_library(armap_drivers_bundle_input
  SOURCES
    src/pulse_tst_table.cpp
    src/sensor_stamper.cpp
    src/lidar_datagram_router.cpp
    src/lidar_recording.cpp
    src/bundle_sensor_reader.cpp
    src/pcap_scan_reader.cpp
    src/sensor_input.cpp
  DEPS armap_bundle armap_clock armap_drivers_net armap_drivers_robosense armap_drivers_xsens armap_drivers_timeserver)
