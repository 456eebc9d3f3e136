# armap_daemon_dds: the daemon's and the pad's DDS side (README.md): the Cyclone C API wrapped
# once (errors, entities, QoS, samples that own their buffers), DdsBridge for armapd and
# PadClient for armap-pad, and DDS Security's files checked (OpenSSL) and set on a participant.

# Cyclone's security plugins (Debian: libddsc0debian puts them in a folder of their own, off the
# loader's path, so a participant names them by full path).
find_package(OpenSSL REQUIRED)
find_path(ARMAP_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/local/lib
  NO_DEFAULT_PATH)
if(NOT ARMAP_DDS_SECURITY_PLUGIN_DIR)
  message(FATAL_ERROR "Cyclone DDS's security plugins (libdds_security_auth.so) not found: install libddsc0debian")
endif()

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
    src/security.cpp
    src/security_monitor.cpp
    src/wait_set.cpp
  DEPS armap_proto
  PRIVATE_DEPS OpenSSL::Crypto)
target_compile_definitions(armap_daemon_dds PRIVATE ARMAP_DDS_SECURITY_PLUGIN_DIR="${ARMAP_DDS_SECURITY_PLUGIN_DIR}")
