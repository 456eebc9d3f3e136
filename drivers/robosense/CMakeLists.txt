# armap_drivers_robosense: RS-16 MSOP/DIFOP decoding (pure, allocation-free per packet) and scan
# assembly. See README.md.
armap_library(armap_drivers_robosense
  SOURCES
    src/azimuth_table.cpp
    src/difop_packet.cpp
    src/lidar_clock_status.cpp
    src/msop_decoder.cpp
    src/msop_packet.cpp
    src/msop_reorder.cpp
    src/rs16_calibration.cpp
    src/rs16_stream.cpp
    src/rs_timestamp.cpp
    src/scan_assembler.cpp
    src/sequence_tracker.cpp
  DEPS armap_core armap_config armap_io)
