# armap_eval: trajectory metrics against ground truth (ATE with Umeyama alignment, KITTI drift,
# evo-style RPE), matching evo's definitions so numbers can be checked with `evo_ape`/`evo_rpe`;
# the map's distance to the ground-truth surface and its completeness (map_accuracy, over core/gicp's k-d tree).
armap_library(armap_eval
  SOURCES
    src/trajectory.cpp
    src/umeyama.cpp
    src/association.cpp
    src/error_stats.cpp
    src/ate.cpp
    src/rpe.cpp
    src/map_sharpness.cpp
    src/odometry_map.cpp
    src/map_accuracy.cpp
    src/visible_surface.cpp
    src/depth_accuracy.cpp
  DEPS armap_core armap_gicp Eigen3::Eigen
  PRIVATE_DEPS armap_io)
