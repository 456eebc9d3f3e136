armap_test(test_mapping SOURCES mapping_test.cpp DEPS armap_mapping)
armap_test(test_mapping_lens_poses SOURCES lens_poses_test.cpp DEPS armap_mapping)
