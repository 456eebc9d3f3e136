# armap_mapping: the pure steps of the offline mapping that sit between the libraries it chains
# (submap, loop, global optimisation, stable map): sweep poses from optimised submaps, each point's
# ray origin at its firing time, and the map as a cloud with normals and observation counts.
armap_library(armap_mapping
  SOURCES src/scan_poses.cpp src/ray_origins.cpp src/map_cloud.cpp src/top_view_picture.cpp src/mount_uncertainty.cpp src/lens_poses.cpp src/image_poses_file.cpp src/lens_depth_maps.cpp src/ar_map_index.cpp src/depth_preview.cpp src/report_page.cpp
  DEPS armap_core armap_io armap_submap armap_stable_map armap_render armap_config armap_global_opt nlohmann_json::nlohmann_json)
