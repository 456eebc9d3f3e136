# Map fusion policies side by side on a simulated bundle + its odometry run, scored against the
# simulator's ground truth (core/stable_map/README.md has the table and how to rerun it). PCL is
# found here only, for the statistical-outlier-removal rows; without it the bench builds without them.
add_executable(stable_map_eval stable_map_eval.cpp pcl_outlier_filter.cpp)
target_link_libraries(stable_map_eval PRIVATE armap_warnings armap_stable_map armap_eval armap_io armap_config
                      armap_bundle nlohmann_json::nlohmann_json)
find_package(PCL 1.13 QUIET COMPONENTS common kdtree filters)
if(PCL_FOUND)
  # PCL's headers are not ours: included as system headers so the warning flags stay on our code.
  target_include_directories(stable_map_eval SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(stable_map_eval PRIVATE ARMAP_WITH_PCL ${PCL_DEFINITIONS})
  target_link_libraries(stable_map_eval PRIVATE ${PCL_LIBRARIES})
else()
  message(STATUS "stable_map_eval: PCL not found, no statistical-outlier-removal rows")
endif()
