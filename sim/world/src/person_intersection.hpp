// A person as a vertical finite cylinder standing on z = 0, intersected analytically.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "armap/sim/world/scene.hpp"

namespace armap::sim {

struct PersonCylinder {
  double radius_m = 0.25, height_m = 1.75;
  Eigen::Vector2d reach_min = Eigen::Vector2d::Zero(), reach_max = Eigen::Vector2d::Zero();  // path box + radius

  static PersonCylinder from_spec(const PersonSpec& p) {
    PersonCylinder c;
    c.radius_m = p.radius_m;
    c.height_m = p.height_m;
    c.reach_min = c.reach_max = p.path.front();
    for (const auto& q : p.path) {
      c.reach_min = c.reach_min.cwiseMin(q);
      c.reach_max = c.reach_max.cwiseMax(q);
    }
    c.reach_min.array() -= p.radius_m;
    c.reach_max.array() += p.radius_m;
    return c;
  }

  // First entry into the cylinder (side or top; a ray starting inside it sees nothing, as a
  // sensor cannot be inside a person) closer than max_range_m.
  bool intersect(const Eigen::Vector2d& centre, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m,
                 double& range_m, Eigen::Vector3d& normal) const {
    const double px = o.x() - centre.x(), py = o.y() - centre.y();
    const double r2 = radius_m * radius_m;
    const double c = px * px + py * py - r2;
    if (c <= 0.0 && o.z() >= 0.0 && o.z() <= height_m) return false;  // origin inside
    const double a = d.x() * d.x() + d.y() * d.y();
    const double b = px * d.x() + py * d.y();  // half of the usual b
    if (a > 1e-18 && c > 0.0) {
      const double disc = b * b - a * c;
      if (disc < 0.0) return false;  // the infinite cylinder is missed: so are side and top
      const double s = (-b - std::sqrt(disc)) / a;
      if (s > 0.0 && s <= max_range_m) {
        const double z = o.z() + s * d.z();
        if (z >= 0.0 && z <= height_m) {
          range_m = s;
          normal = Eigen::Vector3d((px + s * d.x()) / radius_m, (py + s * d.y()) / radius_m, 0.0);
          return true;
        }
      }
    }
    // Top disc, seen from above.
    if (o.z() > height_m && d.z() < 0.0) {
      const double s = (height_m - o.z()) / d.z();
      if (s > 0.0 && s <= max_range_m) {
        const double x = px + s * d.x(), y = py + s * d.y();
        if (x * x + y * y <= r2) {
          range_m = s;
          normal = Eigen::Vector3d::UnitZ();
          return true;
        }
      }
    }
    return false;
  }
};

// The part of a ray that can still meet a person (up to the static hit), for cheap rejection.
struct RaySegment2d {
  Eigen::Vector2d lo, hi;  // box of the segment in xy
  double z_lo;

  static RaySegment2d make(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double length_m) {
    const Eigen::Vector3d e = o + length_m * d;
    return {o.head<2>().cwiseMin(e.head<2>()), o.head<2>().cwiseMax(e.head<2>()), std::min(o.z(), e.z())};
  }
  bool may_reach(const PersonCylinder& c) const {
    return z_lo <= c.height_m && lo.x() <= c.reach_max.x() && hi.x() >= c.reach_min.x() && lo.y() <= c.reach_max.y() &&
           hi.y() >= c.reach_min.y();
  }
  // The same against where the person stands now (a circle of radius_m round centre).
  bool may_reach_at(const Eigen::Vector2d& centre, double radius_m) const {
    return lo.x() <= centre.x() + radius_m && hi.x() >= centre.x() - radius_m && lo.y() <= centre.y() + radius_m &&
           hi.y() >= centre.y() - radius_m;
  }
};

}  // namespace armap::sim
