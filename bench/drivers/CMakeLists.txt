# Driver benchmarks, one file per driver.
# The allocation counters come from tests/support; add it here when the tests are not configured.
if(NOT TARGET armap_test_counting_allocator)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_BINARY_DIR}/tests/support)
endif()
# Xsens: Xbus framer + MTData2 parser throughput (MB/s, messages/s, allocations per message).
add_executable(xsens_bench xsens_bench.cpp)
target_link_libraries(xsens_bench PRIVATE armap_warnings armap_xsens_emulator armap_test_counting_allocator benchmark::benchmark)
target_compile_definitions(xsens_bench PRIVATE ARMAP_DEFAULT_SHARED_DATA="${ARMAP_SHARED_DATA}")
# Time server: CAN frame decoding, µs-since-PPS -> TST per pulse, UNIX-socket transport (frames/s).
add_executable(timeserver_bench timeserver_bench.cpp)
target_link_libraries(timeserver_bench PRIVATE armap_warnings armap_drivers_timeserver benchmark::benchmark)
# RoboSense RS-16: MSOP decode throughput (points/s, one core), stream with scan assembly, allocations per packet.
add_executable(robosense_bench robosense_bench.cpp)
target_link_libraries(robosense_bench PRIVATE armap_warnings armap_drivers_robosense armap_test_counting_allocator benchmark::benchmark)
target_compile_definitions(robosense_bench PRIVATE ARMAP_DEFAULT_SHARED_DATA="${ARMAP_SHARED_DATA}")
# Net: PcapSource read rate and UdpSource loopback burst rate (datagrams/s, one core).
add_executable(net_bench net_bench.cpp)
target_link_libraries(net_bench PRIVATE armap_warnings armap_drivers_net benchmark::benchmark)
