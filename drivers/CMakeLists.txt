# drivers/: wire bytes to typed, TST-stamped samples. Each folder is one device: a pure decoder
# (bytes in, results or a reason out; no I/O, no allocation per packet once warmed up) and the
# transports that feed it (sockets, files, pty, CAN, V4L2, USB). A decoder never does I/O; a
# transport never interprets bytes.
add_subdirectory(net)         # armap_drivers_net: PacketSource over UDP sockets and pcap files
add_subdirectory(robosense)   # armap_drivers_robosense: RS-16 MSOP/DIFOP decoding, scan assembly
add_subdirectory(xsens)       # armap_drivers_xsens: MTData2 parsing, the MTi-3 device session, emulator
add_subdirectory(timeserver)  # armap_drivers_timeserver: CAN codec, SocketCAN and UNIX-socket transports
add_subdirectory(camera)      # armap_drivers_camera: capture sequence, V4L2, libusb and directory backends
add_subdirectory(bundle_input)  # armap_drivers_bundle_input: the lidar datagram router; a bundle (or a pcap) as TST samples
add_subdirectory(replay)      # armap_replay: a bundle played into a running daemon (HIL), the --with-daemon run and its check
