# daemon/: armapd, the rig's real-time acquisition daemon, and what it is built from, one folder
# per library (docs/daemon.md, docs/ARCHITECTURE.md "Who owns what").
add_subdirectory(runtime)  # armap_daemon_runtime: SPSC rings, thread set-up, logging, systemd notify
add_subdirectory(dds)      # armap_daemon_dds: the Cyclone DDS C API wrapped once, DdsBridge, PadClient
add_subdirectory(stages)   # armap_daemon_stages: one stage per thread and the rings between them
add_subdirectory(armapd)   # the armapd executable: the supervisor over the stages
