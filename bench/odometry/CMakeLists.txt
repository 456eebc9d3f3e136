# Whole-odometry time per sweep (p50/p99, split per stage) on a simulated bundle.
add_executable(odometry_bench odometry_bench.cpp)
target_link_libraries(odometry_bench PRIVATE armap_warnings armap_odometry armap_drivers_bundle_input benchmark::benchmark)
