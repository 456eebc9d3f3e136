# armap_global_opt: the global optimisation of the submaps' poses and the tilted lidar's mount
# (paper IV-C, eq. 5-7) in Ceres, which stays inside this library's .cpp files.
armap_library(armap_global_opt
  SOURCES src/edges.cpp src/plane_fit.cpp src/global_optimizer.cpp src/mount_report.cpp src/imu_mount.cpp
  DEPS armap_core armap_submap
  PRIVATE_DEPS armap_gicp Ceres::ceres)
