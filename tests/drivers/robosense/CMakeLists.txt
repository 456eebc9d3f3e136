# tests of drivers/robosense (and of tools/armap-decode, which is a thin front end over it)
armap_test(robosense_msop_packet_test SOURCES msop_packet_test.cpp DEPS armap_drivers_robosense)
armap_test(robosense_difop_packet_test SOURCES difop_packet_test.cpp DEPS armap_drivers_robosense)
armap_test(robosense_msop_decoder_test SOURCES msop_decoder_test.cpp DEPS armap_drivers_robosense)
armap_test(robosense_real_capture_test SOURCES rs16_real_capture_test.cpp DEPS armap_drivers_robosense)
# Reads the Helios-16P ROS 2 bag (sqlite); libsqlite3-dev is in scripts/install-deps.sh.
find_package(SQLite3 REQUIRED)
armap_test(robosense_foreign_lidar_test SOURCES foreign_lidar_test.cpp DEPS armap_drivers_robosense SQLite::SQLite3)
armap_test(robosense_scan_assembler_test SOURCES scan_assembler_test.cpp DEPS armap_drivers_robosense)
armap_test(robosense_stream_test SOURCES rs16_stream_test.cpp DEPS armap_drivers_robosense)
armap_test(robosense_allocation_test SOURCES rs16_allocation_test.cpp DEPS armap_drivers_robosense armap_test_counting_allocator)
# Runs armap-sim (build it first; skipped when absent) and checks decoded points against its ground truth.
armap_test(robosense_sim_ground_truth_test SOURCES rs16_sim_ground_truth_test.cpp DEPS armap_drivers_bundle_input TIMEOUT 600)
# Runs tools/armap-decode (and armap-sim for a bundle); skipped when they are not built.
# A simulated office bundle (sim/scan) decoded with swapped, duplicated and late MSOP datagrams.
armap_test(robosense_msop_reorder_test SOURCES msop_reorder_test.cpp
  DEPS armap_drivers_robosense armap_sim_scan armap_bundle armap_test_support TIMEOUT 600)
