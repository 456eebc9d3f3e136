# armap_drivers_timeserver: the time server on CAN (rig.md "Time server on CAN"): the frame codec
# (pure), the SocketCAN and UNIX-socket transports behind one interface, can.log glue, and the
# "µs since PPS" -> TST resolution the camera capture needs.
armap_library(armap_drivers_timeserver
  SOURCES
    src/ts_frame_kind.cpp
    src/ts_frame_error.cpp
    src/ts_codec.cpp
    src/can_record_socket.cpp
    src/socketcan_transport.cpp
    src/unix_can_transport.cpp
    src/can_log_frames.cpp
    src/pps_offset_tst.cpp
  DEPS armap_core armap_config armap_io)
