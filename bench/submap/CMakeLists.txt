# Submap sizes, build time and loop candidates on an armap-odom output folder (core/submap/README.md).
add_executable(submap_stats submap_stats.cpp)
target_link_libraries(submap_stats PRIVATE armap_warnings armap_bench_odometry_folder armap_submap armap_eval armap_io)
