# Map fusion policies side by side on a simulated bundle + its odometry run, scored against the
# simulator's ground truth (core/stable_map/README.md has the table and how to rerun it).
add_executable(stable_map_eval stable_map_eval.cpp)
target_link_libraries(stable_map_eval PRIVATE armap_warnings armap_stable_map armap_eval armap_io armap_config
                      nlohmann_json::nlohmann_json)
