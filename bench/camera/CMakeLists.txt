# One lens image of the office on one core (the simulator's camera), its ray table and its files.
add_executable(camera_render_bench camera_render_bench.cpp)
target_link_libraries(camera_render_bench PRIVATE armap_warnings armap_sim_camera armap_io armap_config benchmark::benchmark)
