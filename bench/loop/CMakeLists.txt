# Precision and recall of loop-closure verification on a simulated bundle and its odometry, with
# deliberately wrong candidates injected (core/loop/README.md).
add_executable(loop_precision loop_precision.cpp)
target_link_libraries(loop_precision PRIVATE armap_warnings armap_bench_odometry_folder armap_loop armap_submap armap_eval armap_io)
