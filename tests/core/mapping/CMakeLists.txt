armap_test(test_mapping SOURCES mapping_test.cpp DEPS armap_mapping)
