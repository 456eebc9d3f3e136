# extract() on RS-16-sized rotations of a synthetic room (28,800 points per lidar).
add_executable(features_bench features_bench.cpp)
target_link_libraries(features_bench PRIVATE armap_warnings armap_features benchmark::benchmark)
