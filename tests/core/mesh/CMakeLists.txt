armap_test(test_mesh_poisson SOURCES poisson_mesh_test.cpp DEPS armap_mesh)
armap_test(test_mesh_depth_map SOURCES depth_map_test.cpp DEPS armap_mesh armap_io)
