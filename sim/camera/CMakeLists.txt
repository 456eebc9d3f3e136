# armap_sim_camera: the 360 camera's lens images of the simulated world (each pixel's ray through
# the rig's fisheye model, cast by the world's Embree scene, procedurally textured and lit) and the
# true range of every pixel.
armap_library(armap_sim_camera
  SOURCES
    src/lens_rays.cpp
    src/value_noise.cpp
    src/surface_texture.cpp
    src/scene_shader.cpp
    src/lens_renderer.cpp
  DEPS armap_sim_world armap_sim_common armap_config armap_core Eigen3::Eigen)
