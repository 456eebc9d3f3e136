# A lens image's depth map from a mesh, one core (core/mesh; docs/mapping.md "Depth maps").
add_executable(depth_map_bench depth_map_bench.cpp)
target_link_libraries(depth_map_bench PRIVATE armap_warnings armap_mesh benchmark::benchmark)
