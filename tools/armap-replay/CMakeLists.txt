armap_tool(armap-replay SOURCES main.cpp replay_report.cpp DEPS armap_replay nlohmann_json::nlohmann_json)
