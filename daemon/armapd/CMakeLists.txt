# armapd: the supervisor (signals, systemd notify and watchdog, logging) over the stages.
armap_tool(armapd SOURCES main.cpp daemon.cpp DEPS armap_daemon_stages armap_config)
