// Clouds for the loop tests: the registration tests' room (every direction constrained), a bare
// corridor (its axis unobservable) and a hall whose pillars repeat every `pitch_m` (its axis
// observable only up to the pitch), each as a target in its own frame and a source observed from a
// known pose, plus submaps with given odometry poses for candidates.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "armap/gicp/prepared_cloud.hpp"
#include "armap/submap/submap.hpp"
#include "synthetic_scene.hpp"

namespace armap::loop::testing {

inline std::vector<Eigen::Vector3f> all_points(const registration::testing::FeatureScene& s) {
  std::vector<Eigen::Vector3f> pts = s.planars_map;
  pts.insert(pts.end(), s.edges_map.begin(), s.edges_map.end());
  return pts;
}

// An axis-aligned rectangle (one coordinate fixed) sampled every `step` from `phase * step`.
inline void add_rect(std::vector<Eigen::Vector3f>& out, int fixed_axis, double fixed, Eigen::Vector2d lo,
                     Eigen::Vector2d hi, double step, double phase) {
  const int a = (fixed_axis + 1) % 3, b = (fixed_axis + 2) % 3;
  for (double u = lo.x() + phase * step; u <= hi.x(); u += step)
    for (double v = lo.y() + phase * step; v <= hi.y(); v += step) {
      Eigen::Vector3f p;
      p[fixed_axis] = static_cast<float>(fixed);
      p[a] = static_cast<float>(u);
      p[b] = static_cast<float>(v);
      out.push_back(p);
    }
}

// A hall along x, 6 m wide (walls y = +-3), 2.5 m high, from x = -length/2 to +length/2, with a
// 0.4 x 0.4 m floor-to-ceiling pillar against each wall every pitch_m: every pitch looks the same.
inline std::vector<Eigen::Vector3f> make_pillar_hall(double length_m, double pitch_m, double step, double phase) {
  std::vector<Eigen::Vector3f> pts;
  const double h = 0.5 * length_m;
  add_rect(pts, 2, 0.0, {-h, -3.0}, {h, 3.0}, step, phase);   // floor (axes x, y)
  add_rect(pts, 2, 2.5, {-h, -3.0}, {h, 3.0}, step, phase);   // ceiling
  for (const double y : {-3.0, 3.0}) add_rect(pts, 1, y, {0.0, -h}, {2.5, h}, step, phase);  // walls (z, x)
  for (double x = -h + 0.5 * pitch_m; x < h; x += pitch_m)
    for (const double wall : {-3.0, 3.0}) {
      const double inner = wall - std::copysign(0.4, wall);  // the pillar's face towards the hall
      add_rect(pts, 1, inner, {0.0, x - 0.2}, {2.5, x + 0.2}, step, phase);
      for (const double side : {x - 0.2, x + 0.2})
        add_rect(pts, 0, side, {std::min(inner, wall), 0.0}, {std::max(inner, wall), 2.5}, step, phase);  // (y, z)
    }
  return pts;
}

// The points within range_m of the sensor at T_map_sensor, in the sensor's frame.
inline std::vector<Eigen::Vector3f> observe(const std::vector<Eigen::Vector3f>& map, const Pose3d& T_map_sensor,
                                            double range_m) {
  const Pose3d T_sensor_map = T_map_sensor.inverse();
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& p : map) {
    const Eigen::Vector3d q = T_sensor_map * p.cast<double>();
    if (q.norm() <= range_m) out.push_back(q.cast<float>());
  }
  return out;
}

inline submap::Submap submap_at(std::size_t index, const Pose3d& T_map_submap, double path_m) {
  submap::Submap s;
  s.index = index;
  s.T_map_submap = T_map_submap;
  s.path_m = path_m;
  return s;
}

}  // namespace armap::loop::testing
