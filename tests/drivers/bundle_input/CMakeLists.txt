# tests for drivers/bundle_input (label `bundle_input`): simulated bundles made in the test, read back.
armap_test(drivers_bundle_input_reader_test SOURCES bundle_sensor_reader_test.cpp
  DEPS armap_drivers_bundle_input armap_sim_scan armap_sim_sensors armap_test_support nlohmann_json::nlohmann_json
  LABELS bundle_input TIMEOUT 600)
armap_test(drivers_bundle_input_pulse_tst_table_test SOURCES pulse_tst_table_test.cpp
  DEPS armap_drivers_bundle_input LABELS bundle_input)
armap_test(drivers_bundle_input_pcap_scan_reader_test SOURCES pcap_scan_reader_test.cpp
  DEPS armap_drivers_bundle_input armap_sim_scan armap_test_support LABELS bundle_input real TIMEOUT 600)
armap_test(drivers_bundle_input_washing_house_odometry_test SOURCES washing_house_odometry_test.cpp
  DEPS armap_drivers_bundle_input armap_odometry armap_eval LABELS real TIMEOUT 600)
armap_test(drivers_bundle_input_lidar_router_test SOURCES lidar_datagram_router_test.cpp
  DEPS armap_drivers_bundle_input armap_test_support LABELS bundle_input)
