armap_test(test_submap SOURCES submap_test.cpp DEPS armap_submap)
