armap_test(test_core_time SOURCES types/time_test.cpp DEPS armap_core)
armap_test(test_core_pose SOURCES types/pose_test.cpp DEPS armap_core)
armap_test(test_core_scan SOURCES types/scan_test.cpp DEPS armap_core)
armap_test(test_core_kannala_brandt SOURCES types/kannala_brandt_test.cpp DEPS armap_core)
