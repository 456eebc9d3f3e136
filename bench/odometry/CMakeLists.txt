# Whole-odometry time per sweep (p50/p99, split per stage) on a simulated bundle.
add_executable(odometry_bench odometry_bench.cpp)
target_link_libraries(odometry_bench PRIVATE armap_warnings armap_odometry armap_drivers_bundle_input benchmark::benchmark)
# The registration alone against the simulator's truth (de-skew, mounts and map from ground truth).
add_executable(odometry_oracle odometry_oracle.cpp)
target_link_libraries(odometry_oracle PRIVATE armap_warnings armap_odometry armap_features_eval armap_drivers_bundle_input)
