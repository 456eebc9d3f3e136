# drivers/xsens: the Xsens MTi-3 over its UART.
#   armap_drivers_xsens   MTData2 parsing (pure), the device session (serial port, state machine)
#   armap_xsens_emulator  an MTi-3 on a pseudo-terminal, for tests and the replayer
armap_library(armap_drivers_xsens
  SOURCES
    src/data_id.cpp
    src/mtdata2_parser.cpp
    src/output_configuration.cpp
    src/message_ids.cpp
    src/device_error.cpp
    src/device_info.cpp
    src/sync_settings.cpp
    src/imu_sample_from_mtdata2.cpp
  DEPS armap_core armap_io)
