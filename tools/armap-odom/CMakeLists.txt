armap_tool(armap-odom SOURCES main.cpp sensor_input.cpp stage_timer.cpp
  DEPS armap_odometry armap_drivers_bundle_input nlohmann_json::nlohmann_json)
