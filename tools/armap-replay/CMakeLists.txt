# armap-replay: the command line over drivers/replay; --press-captures plays the operator with the
# pad's DDS client (capture_presser), which is why this tool, not the library, links DDS.
armap_tool(armap-replay SOURCES main.cpp replay_report.cpp capture_presser.cpp
  DEPS armap_replay armap_daemon_dds nlohmann_json::nlohmann_json)
