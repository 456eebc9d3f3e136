#include "armap/mapping/ray_origins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace armap::mapping {

RayOrigins::RayOrigins(std::span<const TstUs> stamps, std::span<const Pose3d> poses,
                       std::vector<Eigen::Vector3d> lidar_in_base)
    : stamps_(stamps.begin(), stamps.end()), poses_(poses.begin(), poses.end()), lidar_in_base_(std::move(lidar_in_base)) {
  if (stamps_.size() != poses_.size()) {
    throw std::invalid_argument("RayOrigins: " + std::to_string(stamps_.size()) + " stamps for " +
                                std::to_string(poses_.size()) + " poses");
  }
  for (std::size_t i = 1; i < stamps_.size(); ++i) {
    if (stamps_[i] <= stamps_[i - 1]) {
      throw std::invalid_argument("RayOrigins: sweep stamps do not increase at sweep " + std::to_string(i));
    }
  }
}

Pose3d RayOrigins::pose_at(TstUs t) const {
  if (poses_.empty()) return Pose3d::identity();
  const auto it = std::lower_bound(stamps_.begin(), stamps_.end(), t);
  if (it == stamps_.begin()) return poses_.front();
  if (it == stamps_.end()) return poses_.back();
  const auto b = static_cast<std::size_t>(it - stamps_.begin());
  const double s = static_cast<double>(t - stamps_[b - 1]) / static_cast<double>(stamps_[b] - stamps_[b - 1]);
  return interpolate(poses_[b - 1], poses_[b], s);
}

void RayOrigins::to_map(std::size_t k, const Scan& scan, std::vector<Eigen::Vector3f>& points,
                        std::vector<Eigen::Vector3f>& origins) const {
  if (k >= poses_.size()) throw std::invalid_argument("RayOrigins::to_map: sweep " + std::to_string(k) + " unknown");
  const Pose3d& T = poses_[k];
  const Eigen::Matrix3f R = T.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  // Origins on a 10 ms table over the sweep's time span, per lidar.
  std::int64_t lo = 0, hi = 0;
  for (const LidarPoint& p : scan.points) {
    lo = std::min<std::int64_t>(lo, p.dt_ns);
    hi = std::max<std::int64_t>(hi, p.dt_ns);
  }
  const std::int64_t step_ns = kStepUs * 1000;
  const std::int64_t first = static_cast<std::int64_t>(std::floor(static_cast<double>(lo) / static_cast<double>(step_ns)));
  const std::int64_t last = static_cast<std::int64_t>(std::ceil(static_cast<double>(hi) / static_cast<double>(step_ns)));
  const std::size_t slots = static_cast<std::size_t>(last - first + 1);
  std::vector<Eigen::Vector3f> table(slots * lidar_in_base_.size());
  for (std::size_t s = 0; s < slots; ++s) {
    const Pose3d at = pose_at(scan.stamp_tst_us + (first + static_cast<std::int64_t>(s)) * kStepUs);
    for (std::size_t l = 0; l < lidar_in_base_.size(); ++l) table[s * lidar_in_base_.size() + l] = (at * lidar_in_base_[l]).cast<float>();
  }
  const Eigen::Vector3f nan = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  points.clear();
  origins.clear();
  points.reserve(scan.points.size());
  origins.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) {
    points.push_back(R * Eigen::Vector3f(p.x, p.y, p.z) + t);
    if (p.lidar_id >= lidar_in_base_.size()) {
      origins.push_back(nan);
      continue;
    }
    const auto slot = static_cast<std::size_t>(std::llround(static_cast<double>(p.dt_ns) / static_cast<double>(step_ns)) - first);
    origins.push_back(table[std::min(slot, slots - 1) * lidar_in_base_.size() + p.lidar_id]);
  }
}

}  // namespace armap::mapping
