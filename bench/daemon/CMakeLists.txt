# SpscRing against the mutex + deque reference queue (tests/daemon/mutex_queue.hpp): two-thread
# throughput with 64-byte and 1.6 KB slots, and push-to-pop latency of a paced producer.
# Figures in daemon/runtime/README.md.
add_executable(spsc_ring_bench spsc_ring_bench.cpp)
target_include_directories(spsc_ring_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon)
target_link_libraries(spsc_ring_bench PRIVATE armap_warnings armap_daemon_runtime benchmark::benchmark)

# The receive thread's shape: one poll loop for both lidars (armapd) against a thread per lidar.
# Figures in docs/daemon.md.
add_executable(lidar_receive_bench lidar_receive_bench.cpp)
target_link_libraries(lidar_receive_bench PRIVATE armap_warnings armap_daemon_stages)
