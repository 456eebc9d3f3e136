// Triangulates the hand-written scene primitives (slabs, boxes, walls, cylinders, ellipsoids)
// into Scene::mesh and records each as an Occluder, so faces hidden inside other solids can be
// told apart later.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "armap/sim/world/scene.hpp"

namespace armap::sim {

struct WallOpening {
  int segment = 0;      // index of the polyline segment holding the opening
  double from_m = 0.0;  // along the segment's centre line, from its first point
  double to_m = 0.0;
  double bottom_m = 0.0;  // above the wall's base; 0 for a door
  double top_m = 2.1;     // a lintel fills the wall above unless top_m >= the wall's height
};

struct WallSpec {
  std::vector<Eigen::Vector2d> points;
  bool closed = false;  // the last point joins the first (an outer wall)
  double thickness_m = 0.15;
  double height_m = 3.0;
  double base_z_m = 0.0;
  std::vector<WallOpening> openings;
};

class MeshBuilder {
 public:
  explicit MeshBuilder(Scene& scene) : scene_(scene) {}

  // Corners counter-clockwise seen from outside the solid (the side the face is seen from).
  void add_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    std::uint16_t material);
  void add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                std::uint16_t material);

  // A box of size (x, y, z) whose footprint is centred at centre_xy, rotated by yaw about z,
  // standing on z = base_z_m.
  void add_box(const Eigen::Vector2d& centre_xy, double base_z_m, const Eigen::Vector3d& size_m, double yaw_rad,
               std::uint16_t material);
  // A vertical cylinder as a prism with enough sides that the surface is within
  // max_faceting_error_m of the true circle (vertices outside, facet middles inside).
  void add_cylinder(const Eigen::Vector2d& centre_xy, double radius_m, double z_min_m, double z_max_m,
                    std::uint16_t material);
  // An ellipsoid as a subdivided icosahedron (tree crowns).
  void add_ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii_m, std::uint16_t material);
  // Throws std::invalid_argument (with a reason) for an opening that does not fit its segment.
  void add_wall(const WallSpec& wall, std::uint16_t material);

  // Fills triangle_visible and the bounds. Call once after the last primitive.
  void finish();

  static int cylinder_sides(double radius_m);
  static constexpr double max_faceting_error_m = 0.002;

 private:
  void add_prism_occluder(const std::vector<Eigen::Vector2d>& ccw_footprint, double z_min, double z_max);
  Scene& scene_;
};

}  // namespace armap::sim
