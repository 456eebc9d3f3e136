// Decides whether a point of the static surface belongs in the ground-truth map: it must face
// into the scene's interior, not lie inside another solid (the floor under a cabinet, the part
// of a wall another wall abuts), and not be an upward face above the scanner (tops of cabinets
// and facades that nobody walking through can see).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "armap/sim/world/scene.hpp"

namespace armap::sim {

class SurfaceVisibility {
 public:
  explicit SurfaceVisibility(const Scene& scene);
  // p on the surface, n its outward unit normal.
  bool visible(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const;
  // Whether q lies strictly inside one of the scene's solids.
  bool inside_solid(const Eigen::Vector3d& q) const;

  // How far a probe steps off the surface; far above float vertex rounding (~4 um at 100 m).
  static constexpr double probe_offset_m = 1e-3;

 private:
  const Scene& scene_;
  double max_up_face_z_m_;
  // Occluders binned on a 2D grid over their footprints, so a query tests only a few.
  Eigen::Vector2d grid_origin_ = Eigen::Vector2d::Zero();
  double cell_m_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_begin_;  // CSR layout: nx * ny + 1 offsets
  std::vector<std::uint32_t> cell_items_;
};

}  // namespace armap::sim
