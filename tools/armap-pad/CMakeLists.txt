# armap-pad: the touch-pad client of armapd. Its views are a library of their own so the tests
# render them without DDS or a terminal.
add_library(armap_pad_view STATIC coverage_sketch.cpp state_json.cpp watch_view.cpp)
target_include_directories(armap_pad_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(armap_pad_view PUBLIC armap_daemon_dds nlohmann_json::nlohmann_json PRIVATE armap_warnings)

armap_tool(armap-pad SOURCES main.cpp request_command.cpp state_command.cpp watch_command.cpp
  DEPS armap_pad_view armap_daemon_dds)
