# armap_daemon_dds: the daemon's and the pad's DDS side (README.md): the Cyclone C API wrapped
# once (errors, entities, QoS, samples that own their buffers), DdsBridge for armapd and
# PadClient for armap-pad.
armap_library(armap_daemon_dds
  SOURCES
    src/command.cpp
    src/command_ledger.cpp
    src/command_messages.cpp
    src/dds_bridge.cpp
    src/dds_error.cpp
    src/fields.cpp
    src/matching.cpp
    src/message_names.cpp
    src/pad_client.cpp
    src/participant.cpp
    src/qos.cpp
    src/wait_set.cpp
  DEPS armap_proto)
