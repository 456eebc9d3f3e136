# armap_stable_map: map fusion of posed scans (plain stitching, LOAM eq. 8, the paper's stable map
# eq. 9-10 with free-space evidence) and its evaluation against the simulator's ground truth.
armap_library(armap_stable_map
  SOURCES
    src/voxel_index.cpp
    src/occupancy_blocks.cpp
    src/map_fusion.cpp
    src/map_normals.cpp
    src/surface_support.cpp
    src/walk_floor.cpp
    src/map_eval.cpp
  DEPS armap_core Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
