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
  std::vector<Eigen::Vector3i> triangles;       // indices into vertices, counter-clockwise seen from outside
  std::vector<std::uint16_t> triangle_material; // index into Scene::materials, one per triangle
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
};

struct RouteWaypoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double stop_s = 0.0;      // > 0: the operator stops here this long (camera capture)
};

struct RouteSpec {
  std::vector<RouteWaypoint> waypoints;  // the operator's walk, revisiting places (loops)
  double cruise_speed_m_s = 1.2;
  bool loop_back_to_start = true;        // after the last waypoint, walk to the first and repeat
};

struct Scene {
  std::string name;
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();
  std::vector<Material> materials;
  StaticMesh mesh;
  std::vector<PersonSpec> people;
  RouteSpec route;
  double base_height_m = 1.3;  // height of the base frame (IMU) above the floor while walking
};

// Loads a scene file; throws std::runtime_error naming the file, the key and what was expected.
Scene load_scene(const std::string& path);
// The folder holding the built-in scenes (office, campus, outdoor): ARMAP_SCENE_DIR if set, else
// the source tree's sim/scenes compiled in as a default.
std::string default_scene_dir();
// default_scene_dir() + "/" + name + ".yaml"
std::string scene_path(const std::string& name);

}  // namespace armap::sim
