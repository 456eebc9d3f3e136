#include "armap/submap/submap_builder.hpp"

#include <algorithm>
#include <stdexcept>

namespace armap::submap {

SubmapBuilder::SubmapBuilder(const SubmapParams& params)
    : params_(params), grid_params_{params.voxel_m, 2'000'000} {
  if (!(params_.max_length_m > 0) || !(params_.max_turn_rad > 0) || !(params_.max_duration_s > 0) ||
      params_.max_scans == 0) {
    throw std::invalid_argument("SubmapParams: max_length_m, max_turn_rad, max_duration_s and max_scans must be > 0");
  }
  odometry::DecimatedMap{grid_params_};  // throws for a voxel outside its range
}

bool SubmapBuilder::full(TstUs stamp_tst_us, const Pose3d& T_map_base) const {
  if (scans_.empty()) return false;
  if (scans_.size() >= params_.max_scans) return true;
  const Pose3d& first = T_map_scan_.front();
  const double walked = walked_m_ - path_at_scan_.front();
  const double turned = so3_log((first.inverse() * T_map_base).rotation()).norm();
  const double span_s = tst_to_seconds(stamp_tst_us - stamps_.front());
  return walked >= params_.max_length_m || turned >= params_.max_turn_rad || span_s >= params_.max_duration_s;
}

std::optional<Submap> SubmapBuilder::add_scan(std::size_t scan_index, TstUs stamp_tst_us, const Pose3d& T_map_base,
                                              const Scan& deskewed_base) {
  if (have_last_) walked_m_ += (T_map_base.translation() - last_pose_.translation()).norm();
  last_pose_ = T_map_base;
  have_last_ = true;
  std::optional<Submap> closed;
  if (full(stamp_tst_us, T_map_base)) closed = close();
  const float position = static_cast<float>(scans_.size());
  scans_.push_back(scan_index);
  stamps_.push_back(stamp_tst_us);
  T_map_scan_.push_back(T_map_base);
  path_at_scan_.push_back(walked_m_);
  const Pose3d T_first_scan = T_map_scan_.front().inverse() * T_map_base;
  // Lidar ids in the order they appear; a sweep holds one or two lidars, so the scans are few.
  std::vector<std::uint8_t> ids;
  for (const LidarPoint& p : deskewed_base.points) {
    if (ids.empty() || (ids.back() != p.lidar_id && std::find(ids.begin(), ids.end(), p.lidar_id) == ids.end())) {
      ids.push_back(p.lidar_id);
    }
  }
  for (const std::uint8_t id : ids) {
    split_.points.clear();
    split_.stamp_tst_us = deskewed_base.stamp_tst_us;
    split_.frame = deskewed_base.frame;
    for (const LidarPoint& p : deskewed_base.points) {
      if (p.lidar_id != id) continue;
      split_.points.push_back(p);
      split_.points.back().intensity = position;
    }
    auto& grid = grids_[id];
    if (!grid) grid = std::make_unique<odometry::DecimatedMap>(grid_params_);
    grid->add(split_, T_first_scan);
  }
  return closed;
}

std::optional<Submap> SubmapBuilder::finish() {
  if (scans_.empty()) return std::nullopt;
  return close();
}

Submap SubmapBuilder::close() {
  Submap s;
  s.index = next_index_++;
  s.first_scan = scans_.front();
  s.middle = scans_.size() / 2;
  s.stamp_tst_us = stamps_[s.middle];
  s.T_map_submap = T_map_scan_[s.middle];
  s.path_m = path_at_scan_[s.middle];
  const Pose3d T_submap_map = s.T_map_submap.inverse();
  for (const Pose3d& T : T_map_scan_) s.T_submap_scan.push_back(T_submap_map * T);
  // The grid was filled in the first sweep's frame.
  const Pose3d T_submap_first = s.T_submap_scan.front();
  const Eigen::Matrix3f r = T_submap_first.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T_submap_first.translation().cast<float>();
  std::size_t total = 0;
  for (const auto& [id, grid] : grids_) total += grid->voxels();
  s.points.reserve(total);
  s.point_scan.reserve(total);
  for (const auto& [id, grid] : grids_) {
    const io::PointCloud cloud = grid->cloud();
    if (cloud.points.empty()) continue;
    Submap::LidarRange range{id, s.points.size(), s.points.size() + cloud.points.size()};
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      s.points.push_back(r * cloud.points[i] + t);
      s.point_scan.push_back(cloud.intensity[i]);
    }
    s.lidars.push_back(range);
  }
  s.scans = std::move(scans_);
  s.scan_stamps_tst_us = std::move(stamps_);
  scans_ = {};
  stamps_ = {};
  T_map_scan_.clear();
  path_at_scan_.clear();
  grids_.clear();
  return s;
}

}  // namespace armap::submap
