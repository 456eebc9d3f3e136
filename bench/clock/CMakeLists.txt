# IMU sample clock: ns per stamp in steady state (few runs) and with hostile input (max_runs runs).
add_executable(clock_bench clock_bench.cpp)
target_link_libraries(clock_bench PRIVATE armap_warnings armap_clock benchmark::benchmark)
# BundleSensorReader over a whole bundle (events/s, one core): ARMAP_BENCH_BUNDLE or the source
# tree's out/office-seed1 (a 60 s office session made by armap-sim); skipped when absent.
add_executable(bundle_input_bench bundle_input_bench.cpp)
target_link_libraries(bundle_input_bench PRIVATE armap_warnings armap_drivers_bundle_input benchmark::benchmark)
target_compile_definitions(bundle_input_bench PRIVATE ARMAP_DEFAULT_BENCH_BUNDLE="${PROJECT_SOURCE_DIR}/out/office-seed1")
