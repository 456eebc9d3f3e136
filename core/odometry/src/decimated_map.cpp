#include "armap/odometry/decimated_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace armap::odometry {
namespace {

constexpr std::int64_t kHalfRange = std::int64_t{1} << 20;  // 21 bits a coordinate, 63 in the key

std::uint64_t pack(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return (static_cast<std::uint64_t>(ix + kHalfRange) << 42) | (static_cast<std::uint64_t>(iy + kHalfRange) << 21) |
         static_cast<std::uint64_t>(iz + kHalfRange);
}

std::int64_t unpack(std::uint64_t key, int shift) {
  return static_cast<std::int64_t>((key >> shift) & ((std::uint64_t{1} << 21) - 1)) - kHalfRange;
}

}  // namespace

DecimatedMap::DecimatedMap(const DecimatedMapParams& params) : params_(params), voxel_m_(params.voxel_m) {
  if (!(params.voxel_m >= 1e-3 && params.voxel_m <= 100.0)) {
    throw std::invalid_argument("map voxel must be 0.001..100 m, got " + std::to_string(params.voxel_m));
  }
  if (params.max_voxels == 0) throw std::invalid_argument("map max_voxels must be at least 1");
}

void DecimatedMap::add(const Scan& deskewed, const Pose3d& T_map_base) {
  if (!have_stamp_) {
    first_stamp_tst_us_ = deskewed.stamp_tst_us;
    have_stamp_ = true;
  }
  const float t_s = static_cast<float>(tst_to_seconds(deskewed.stamp_tst_us - first_stamp_tst_us_));
  const Eigen::Matrix3d R = T_map_base.rotation().toRotationMatrix();
  const Eigen::Vector3d t = T_map_base.translation();
  for (const LidarPoint& p : deskewed.points) {
    const Eigen::Vector3d m = R * Eigen::Vector3f(p.x, p.y, p.z).cast<double>() + t;
    if (!m.allFinite()) continue;
    Eigen::Vector3d offset;
    Voxel* v = voxel_of(m, t_s, offset);
    if (v == nullptr) {
      ++points_dropped_;
      continue;
    }
    v->dx += static_cast<float>(offset.x());
    v->dy += static_cast<float>(offset.y());
    v->dz += static_cast<float>(offset.z());
    v->intensity += p.intensity;
    ++v->count;
    ++points_added_;
  }
}

DecimatedMap::Voxel* DecimatedMap::voxel_of(const Eigen::Vector3d& m, float t_s, Eigen::Vector3d& offset) {
  for (;;) {
    const Eigen::Vector3d g = m / voxel_m_;
    const Eigen::Vector3d corner = g.array().floor();
    if ((corner.array().abs() >= static_cast<double>(kHalfRange)).any()) return nullptr;
    offset = (g - corner) * voxel_m_;
    const std::uint64_t key = pack(static_cast<std::int64_t>(corner.x()), static_cast<std::int64_t>(corner.y()),
                                   static_cast<std::int64_t>(corner.z()));
    // Neighbours along a ring mostly share a voxel: one remembered voxel saves most hash lookups.
    // Element pointers of an unordered_map survive rehashing.
    if (last_voxel_ != nullptr && key == last_key_) return last_voxel_;
    auto it = voxels_.find(key);
    if (it == voxels_.end()) {
      if (voxels_.size() >= params_.max_voxels) {
        coarsen();  // then bin the point again on the grid twice as coarse
        continue;
      }
      it = voxels_.emplace(key, Voxel{}).first;
      it->second.t_s = t_s;
    }
    last_key_ = key;
    last_voxel_ = &it->second;
    return last_voxel_;
  }
}

void DecimatedMap::coarsen() {
  const double old_m = voxel_m_;
  voxel_m_ *= 2.0;
  ++coarsenings_;
  std::unordered_map<std::uint64_t, Voxel> merged;
  merged.reserve(voxels_.size() / 2);
  for (const auto& [key, v] : voxels_) {
    const std::int64_t i[3] = {unpack(key, 42), unpack(key, 21), unpack(key, 0)};
    std::int64_t j[3];
    float shift[3];
    for (int k = 0; k < 3; ++k) {
      j[k] = i[k] >= 0 ? i[k] / 2 : -((-i[k] + 1) / 2);  // floor(i / 2)
      shift[k] = static_cast<float>(static_cast<double>(i[k] - 2 * j[k]) * old_m);  // old corner - new corner
    }
    Voxel& m = merged[pack(j[0], j[1], j[2])];
    const auto n = static_cast<float>(v.count);
    m.t_s = m.count == 0 ? v.t_s : std::min(m.t_s, v.t_s);
    m.dx += v.dx + shift[0] * n;
    m.dy += v.dy + shift[1] * n;
    m.dz += v.dz + shift[2] * n;
    m.intensity += v.intensity;
    m.count += v.count;
  }
  voxels_.swap(merged);
  last_voxel_ = nullptr;
}

io::PointCloud DecimatedMap::cloud() const {
  std::vector<std::uint64_t> keys;
  keys.reserve(voxels_.size());
  for (const auto& [key, voxel] : voxels_) keys.push_back(key);
  std::sort(keys.begin(), keys.end());  // hash order differs between standard libraries
  io::PointCloud c;
  c.points.reserve(keys.size());
  c.intensity.reserve(keys.size());
  c.time_s.reserve(keys.size());
  for (const std::uint64_t key : keys) {
    const Voxel& v = voxels_.at(key);
    const auto n = static_cast<float>(v.count);
    const Eigen::Vector3d corner(static_cast<double>(unpack(key, 42)), static_cast<double>(unpack(key, 21)),
                                 static_cast<double>(unpack(key, 0)));
    const Eigen::Vector3d mean =
        corner * voxel_m_ + Eigen::Vector3f(v.dx / n, v.dy / n, v.dz / n).cast<double>();
    c.points.push_back(mean.cast<float>());
    c.intensity.push_back(v.intensity / n);
    c.time_s.push_back(static_cast<double>(v.t_s));
  }
  if (have_stamp_) c.stamp_tst_us = first_stamp_tst_us_;
  return c;
}

}  // namespace armap::odometry
