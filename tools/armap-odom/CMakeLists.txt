armap_tool(armap-odom SOURCES main.cpp stage_timer.cpp
  DEPS armap_odometry armap_drivers_bundle_input nlohmann_json::nlohmann_json)
