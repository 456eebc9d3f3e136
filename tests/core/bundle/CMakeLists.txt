armap_test(test_bundle_manifest SOURCES manifest_test.cpp DEPS armap_bundle)
armap_test(test_bundle_captures_log SOURCES captures_log_test.cpp DEPS armap_bundle)
armap_test(test_bundle_reader SOURCES bundle_reader_test.cpp DEPS armap_bundle)
armap_test(test_bundle_recovery SOURCES bundle_recovery_test.cpp DEPS armap_bundle)
# Hostile variants of a bundle simulated in the test (sim/scan).
armap_test(test_bundle_power_loss_tails SOURCES power_loss_tail_test.cpp
  DEPS armap_bundle armap_sim_scan armap_test_support TIMEOUT 600)
armap_test(test_bundle_reader_rules SOURCES reader_rules_test.cpp
  DEPS armap_bundle armap_sim_scan armap_test_support TIMEOUT 600)
