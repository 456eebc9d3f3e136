# tests of core/features (synthetic geometry, the eval library, the real RS-16 capture)
armap_test(features_extractor_test SOURCES feature_extractor_test.cpp DEPS armap_features)
armap_test(features_allocation_test SOURCES feature_allocation_test.cpp DEPS armap_features armap_test_counting_allocator)
armap_test(features_surface_truth_test SOURCES surface_truth_test.cpp DEPS armap_features_eval)
# Reads $ARMAP_SHARED_DATA/rs16-washing-house through drivers/net + drivers/robosense; skipped when absent.
armap_test(features_real_capture_test SOURCES feature_real_capture_test.cpp
           DEPS armap_features armap_drivers_robosense armap_drivers_net armap_config)
