# daemon/: armapd, the rig's real-time acquisition daemon, and what it is built from.
add_subdirectory(runtime)  # armap_daemon_runtime: SPSC rings, thread set-up, logging, systemd notify
