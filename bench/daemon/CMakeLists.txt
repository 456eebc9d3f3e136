# SpscRing against the mutex + deque reference queue (tests/daemon/mutex_queue.hpp): two-thread
# throughput with 64-byte and 1.6 KB slots, and push-to-pop latency of a paced producer.
# Figures in daemon/runtime/README.md.
add_executable(spsc_ring_bench spsc_ring_bench.cpp)
target_include_directories(spsc_ring_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/daemon)
target_link_libraries(spsc_ring_bench PRIVATE armap_warnings armap_daemon_runtime benchmark::benchmark)
