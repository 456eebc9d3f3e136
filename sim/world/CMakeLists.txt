# armap_sim_world: the simulated world (scene files -> triangle mesh, Embree ray casting, people,
# the operator's walk, ground-truth surface samples).
armap_library(armap_sim_world
  SOURCES
    src/yaml_fields.cpp
    src/mesh_builder.cpp
    src/wall_mesher.cpp
    src/surface_visibility.cpp
    src/scene_loader.cpp
    src/scene_paths.cpp
    src/ray_caster.cpp
    src/people.cpp
    src/route_spline.cpp
    src/corner_pace.cpp
    src/speed_profile.cpp
    src/operator_trajectory.cpp
    src/surface_sampler.cpp
  DEPS armap_core armap_sim_common Eigen3::Eigen
  PRIVATE_DEPS armap_config embree yaml-cpp)
target_compile_definitions(armap_sim_world PRIVATE
  ARMAP_DEFAULT_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
