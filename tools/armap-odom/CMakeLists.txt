armap_tool(armap-odom SOURCES main.cpp
  DEPS armap_bundle_odometry armap_odometry nlohmann_json::nlohmann_json)
