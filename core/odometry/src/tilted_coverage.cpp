#include "armap/odometry/tilted_coverage.hpp"

#include <cmath>
#include <stdexcept>

namespace armap::odometry {

TiltedCoverage::TiltedCoverage(std::uint8_t tilted_lidar_id, const TiltedCoverageParams& params)
    : tilted_(tilted_lidar_id), params_(params) {
  if (!(params_.cell_m > 0) || !(params_.radius_m > 0) || !(params_.max_range_m > 0) || !(params_.below_base_m >= 0) || params_.min_points < 1 ||
      params_.min_points > 65535 || params_.keep_every < 1) {
    throw std::invalid_argument("TiltedCoverageParams: cell, radius and range > 0; min_points 1..65535; keep_every >= 1");
  }
}

std::int32_t TiltedCoverage::cell_of(double v) const { return static_cast<std::int32_t>(std::floor(v / params_.cell_m)); }

void TiltedCoverage::add_sweep(const Scan& deskewed_base, const Pose3d& T_map_base) {
  const Eigen::Matrix3d r = T_map_base.rotation_matrix();
  const Eigen::Vector3d t = T_map_base.translation();
  const double max_range_sq = params_.max_range_m * params_.max_range_m;
  for (const LidarPoint& p : deskewed_base.points) {
    if (p.lidar_id != tilted_) continue;
    if (seen_++ % static_cast<std::uint64_t>(params_.keep_every) != 0) continue;
    const Eigen::Vector3d q(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
    const double range_sq = q.squaredNorm();
    if (!std::isfinite(range_sq) || range_sq > max_range_sq) continue;
    const Eigen::Vector3d m = r * q + t;
    if (m.z() > t.z() - params_.below_base_m) continue;
    std::uint16_t& count = counts_[key(cell_of(m.x()), cell_of(m.y()))];
    if (count < params_.min_points && ++count == params_.min_points) ++covered_;
  }
}

double TiltedCoverage::uncovered_share(const Eigen::Vector3d& position_map) const {
  const int reach = static_cast<int>(std::ceil(params_.radius_m / params_.cell_m));
  const std::int32_t ci = cell_of(position_map.x()), cj = cell_of(position_map.y());
  int cells = 0, uncovered = 0;
  for (int di = -reach; di <= reach; ++di) {
    for (int dj = -reach; dj <= reach; ++dj) {
      // The cell's centre within the radius of the operator.
      const double cx = (ci + di + 0.5) * params_.cell_m - position_map.x();
      const double cy = (cj + dj + 0.5) * params_.cell_m - position_map.y();
      if (cx * cx + cy * cy > params_.radius_m * params_.radius_m) continue;
      ++cells;
      const auto it = counts_.find(key(ci + di, cj + dj));
      if (it == counts_.end() || it->second < params_.min_points) ++uncovered;
    }
  }
  return cells == 0 ? 0.0 : static_cast<double>(uncovered) / cells;
}

}  // namespace armap::odometry
