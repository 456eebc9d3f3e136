# benchmarks (Google Benchmark); each prints figures that go into docs/
# RS-16 simulator throughput, both lidars on the office scene (packets/s, points/s, per-point cost).
add_executable(lidar_sim_bench lidar_sim_bench.cpp)
target_link_libraries(lidar_sim_bench PRIVATE armap_warnings armap_sim_sensors benchmark::benchmark)
