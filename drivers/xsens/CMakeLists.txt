find_package(Threads REQUIRED)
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
    src/serial_port.cpp
    src/session_config.cpp
    src/session_events.cpp
    src/mti3_session_machine.cpp
    src/mti3_session.cpp
  DEPS armap_core armap_io armap_config)
armap_library(armap_xsens_emulator
  SOURCES
    src/emulator/mtdata2_writer.cpp
    src/emulator/pseudo_terminal.cpp
    src/emulator/mti3_emulator.cpp
  DEPS armap_drivers_xsens Threads::Threads)
