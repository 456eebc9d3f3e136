# armap_mesh: the map's surface (paper IV-E): Poisson reconstruction (Open3D, inside
# poisson_mesh.cpp only), trimming so that it invents no surface, mesh.ply, ray casting against it
# (Embree, inside mesh_raycaster.cpp only) and the lens images' depth maps.
armap_library(armap_mesh
  SOURCES
    src/triangle_mesh.cpp
    src/poisson_mesh.cpp
    src/mesh_trim.cpp
    src/mesh_raycaster.cpp
    src/depth_map.cpp
  DEPS armap_core Eigen3::Eigen
  PRIVATE_DEPS armap_io armap_gicp Open3D::Open3D embree)
