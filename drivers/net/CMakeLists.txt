# armap_drivers_net: the PacketSource the lidar decoders read from, over the rig's UDP sockets
# (recvmmsg, kernel timestamps, sized receive buffers) or over a pcap file (a bundle's lidar.pcap).
armap_library(armap_drivers_net
  SOURCES
    src/datagram_batch.cpp
    src/udp_binding.cpp
    src/receive_buffer.cpp
    src/udp_source.cpp
    src/pcap_source.cpp
  DEPS armap_core armap_io armap_config)
