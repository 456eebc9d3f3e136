# benchmarks (Google Benchmark); each prints figures that go into docs/
# Ray casting throughput of the simulated world (rays/s, one core) on the built-in scenes.
add_executable(raycast_bench raycast_bench.cpp)
target_link_libraries(raycast_bench PRIVATE armap_warnings armap_sim_world benchmark::benchmark)
# RS-16 simulator throughput, both lidars on the office scene (packets/s, points/s, per-point cost).
add_executable(lidar_sim_bench lidar_sim_bench.cpp)
target_link_libraries(lidar_sim_bench PRIVATE armap_warnings armap_sim_sensors benchmark::benchmark)
# Reading an armap-odom output folder's sweeps, for the benches that work on a recorded run.
add_library(armap_bench_odometry_folder STATIC common/odometry_folder.cpp)
target_include_directories(armap_bench_odometry_folder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(armap_bench_odometry_folder PUBLIC armap_io armap_core PRIVATE armap_warnings armap_eval)
add_subdirectory(drivers)
add_subdirectory(daemon)
add_subdirectory(clock)
add_subdirectory(features)
add_subdirectory(registration)
add_subdirectory(gicp)
add_subdirectory(odometry)
add_subdirectory(submap)
add_subdirectory(loop)
add_subdirectory(stable_map)
add_subdirectory(global_opt)
add_subdirectory(render)
add_subdirectory(camera)
