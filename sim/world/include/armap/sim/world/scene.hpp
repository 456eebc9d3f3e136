// A synthetic scene, loaded from a scene file in sim/scenes/ (data, not code).
//
// World frame: metres, z up, floor at z = 0. Static geometry is kept as a triangle mesh with a
// material per triangle (what the lidar sees and what ground_truth/map.ply samples); people are
// kept as moving vertical cylinders (they are ray cast analytically and never enter the
// ground-truth map).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace armap::sim {

struct Material {
  std::string name;
  double reflectivity = 50.0;  // RS-16 reflectivity at normal incidence: 0..100 diffuse, >100 retro
};

struct StaticMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;        // indices into vertices, counter-clockwise seen from outside
  std::vector<std::uint16_t> triangle_material;  // index into Scene::materials, one per triangle
  // Triangles whose samples belong in the ground-truth map (false for faces nobody can see, such
  // as the underside of a box standing on the floor).
  std::vector<std::uint8_t> triangle_visible;
};

struct PersonSpec {
  std::string id;
  double radius_m = 0.25;
  double height_m = 1.75;
  double speed_m_s = 1.0;
  std::vector<Eigen::Vector2d> path;  // walked forth and back, starting at path[0]
  double start_delay_s = 0.0;         // stands at path[0] until then
  double reflectivity = 25.0;         // clothing, RS-16 scale
};

struct RouteWaypoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double stop_s = 0.0;  // > 0: the operator stops here this long (camera capture)
};

struct RouteSpec {
  std::vector<RouteWaypoint> waypoints;  // the operator's walk, revisiting places (loops)
  double cruise_speed_m_s = 1.2;
  bool loop_back_to_start = true;  // after the last waypoint, walk to the first and repeat
};

// A solid the scene was built from, kept so the surface sampler can drop surface points that lie
// inside another solid (the floor under a cabinet, a wall's side where another wall abuts it).
// prism: the convex footprint {p : n_k . p <= d_k} extruded over [z_min, z_max];
// cylinder: a vertical disc (centre, radius) extruded; ellipsoid: centre and radii.
struct Occluder {
  enum class Kind : std::uint8_t { prism, cylinder, ellipsoid };
  Kind kind = Kind::prism;
  std::vector<Eigen::Vector3d> half_planes;  // prism: (n_x, n_y, d), n unit
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();  // cylinder: x; ellipsoid: all three
  double z_min = 0.0, z_max = 0.0;
  Eigen::Vector2d xy_min = Eigen::Vector2d::Zero(), xy_max = Eigen::Vector2d::Zero();  // footprint box
};

struct Scene {
  std::string name;
  // Bounding box of the static mesh.
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();
  // The space a scanner inside the scene can see (the scene file's `interior`): surfaces facing
  // out of it (the outside of the outer walls, the top of the ceiling) are left out of the map.
  Eigen::Vector3d interior_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d interior_max = Eigen::Vector3d::Zero();
  // More of that space, where the interior opens (`interior_openings`: the streets leaving a
  // square, seen through the gaps between facades); the route stays in the interior box.
  struct Box {
    Eigen::Vector3d min, max;
  };
  std::vector<Box> interior_openings;
  std::vector<Occluder> occluders;
  std::vector<Material> materials;
  StaticMesh mesh;
  std::vector<PersonSpec> people;
  RouteSpec route;
  double base_height_m = 1.3;  // height of the base frame (IMU) above the floor while walking
};

// Loads a scene file; throws std::runtime_error naming the file, the key and what was expected.
Scene load_scene(const std::string& path);
// The folder holding the built-in scenes (office, campus, outdoor): ARMAP_SCENE_DIR if set, else
// the installed share/armap/scenes, else the source tree's sim/scenes (armap/config/shipped_files.hpp).
std::string default_scene_dir();
// default_scene_dir() + "/" + name + ".yaml"
std::string scene_path(const std::string& name);

}  // namespace armap::sim
