# IMU sample clock: ns per stamp in steady state (few runs) and with hostile input (max_runs runs).
add_executable(clock_bench clock_bench.cpp)
target_link_libraries(clock_bench PRIVATE armap_warnings armap_clock benchmark::benchmark)
