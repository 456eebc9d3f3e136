# Local feature map (voxel hash, bounded around the operator) and LOAM-style scan-to-map
# registration (paper IV-B): point-to-line for edges, point-to-plane for planar points.
armap_library(armap_registration
  SOURCES src/voxel_hash.cpp src/feature_map.cpp src/local_geometry.cpp src/robust_kernel.cpp
          src/degeneracy.cpp src/feature_matcher.cpp src/scan_to_map.cpp
          src/mount_registration.cpp
  DEPS armap_core Eigen3::Eigen)
