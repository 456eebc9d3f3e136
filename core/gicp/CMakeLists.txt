# GICP between two submaps (paper IV-C, loop closure): voxel grid, k-d tree, plane-regularised
# covariances, Levenberg-Marquardt on SE(3), and the signals a loop verification reads.
armap_library(armap_gicp
  SOURCES src/voxel_grid.cpp src/kd_tree.cpp src/neighbour_graph.cpp src/covariance.cpp src/prepared_cloud.cpp
          src/gicp.cpp
  DEPS armap_core armap_registration Eigen3::Eigen)
