# The synthetic rooms of tests/core/registration (surfaces sampled on grids, known poses) are the
# GICP scenes too.
armap_test(test_gicp_kd_tree SOURCES kd_tree_test.cpp DEPS armap_gicp armap_test_support)
armap_test(test_gicp_voxel_grid SOURCES voxel_grid_test.cpp DEPS armap_gicp)
armap_test(test_gicp_covariance SOURCES covariance_test.cpp DEPS armap_gicp)
armap_test(test_gicp_neighbour_graph SOURCES neighbour_graph_test.cpp DEPS armap_gicp)
armap_test(test_gicp_align SOURCES gicp_test.cpp DEPS armap_gicp armap_registration_test_scenes)
