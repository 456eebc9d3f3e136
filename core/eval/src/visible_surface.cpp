#include "armap/eval/visible_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace armap::eval {
namespace {

// A dense bit per voxel over the ground truth's bounding box: a ray steps through hundreds of
// voxels and each step is one bit test (a hash lookup per step made the cast ten times slower).
class VoxelBits {
 public:
  VoxelBits(const Eigen::Vector3d& lo, const Eigen::Vector3i& dims, double voxel)
      : lo_(lo), dims_(dims), voxel_(voxel),
        bits_((static_cast<std::size_t>(dims.x()) * dims.y() * dims.z() + 63) / 64, 0) {}
  const Eigen::Vector3i& dims() const { return dims_; }
  bool inside(const Eigen::Vector3i& v) const {
    return (v.array() >= 0).all() && (v.array() < dims_.array()).all();
  }
  std::size_t index(const Eigen::Vector3i& v) const {
    return (static_cast<std::size_t>(v.z()) * dims_.y() + v.y()) * dims_.x() + v.x();
  }
  Eigen::Vector3i voxel_of(const Eigen::Vector3d& p) const {
    return ((p - lo_) / voxel_).array().floor().cast<int>();
  }
  void set(std::size_t i) { bits_[i >> 6] |= std::uint64_t{1} << (i & 63); }
  bool test(std::size_t i) const { return (bits_[i >> 6] >> (i & 63)) & 1; }
  const Eigen::Vector3d& lo() const { return lo_; }
  double voxel() const { return voxel_; }

 private:
  Eigen::Vector3d lo_;
  Eigen::Vector3i dims_;
  double voxel_;
  std::vector<std::uint64_t> bits_;
};

// Amanatides & Woo: the first occupied voxel along the ray within max_range, or false.
bool first_hit(const VoxelBits& occ, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double min_range,
               double max_range, std::size_t& hit) {
  Eigen::Vector3i v = occ.voxel_of(origin);
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    const double boundary = occ.lo()[a] + (v[a] + (dir[a] > 0 ? 1 : 0)) * occ.voxel();
    step[a] = dir[a] > 0 ? 1 : -1;
    t_delta[a] = dir[a] != 0 ? occ.voxel() / std::abs(dir[a]) : std::numeric_limits<double>::infinity();
    t_max[a] = dir[a] != 0 ? (boundary - origin[a]) / dir[a] : std::numeric_limits<double>::infinity();
  }
  double t = 0;
  while (t <= max_range) {
    if (occ.inside(v)) {
      const std::size_t i = occ.index(v);
      if (occ.test(i)) {
        // Something this close blocks the ray but the lidar reports nothing (its minimum range).
        if (t < min_range) return false;
        hit = i;
        return true;
      }
    } else {
      for (int a = 0; a < 3; ++a) {
        if ((v[a] < 0 && step[a] < 0) || (v[a] >= occ.dims()[a] && step[a] > 0)) return false;  // left the box
      }
    }
    int a = t_max.x() < t_max.y() ? (t_max.x() < t_max.z() ? 0 : 2) : (t_max.y() < t_max.z() ? 1 : 2);
    t = t_max[a];
    t_max[a] += t_delta[a];
    v[a] += step[a];
  }
  return false;
}

}  // namespace

std::vector<std::uint8_t> ray_cast_visible(std::span<const Eigen::Vector3f> gt_points,
                                           std::span<const Pose3d> T_map_base, std::span<const LidarBeams> lidars,
                                           const RayCastVisibilityParams& params) {
  if (!(params.voxel_m > 0) || !(params.azimuth_step_deg > 0) || params.azimuth_step_deg > 90 ||
      params.max_voxels < 1) {
    throw std::invalid_argument("ray-cast visibility: voxel_m > 0, azimuth_step_deg in (0, 90], max_voxels >= 1");
  }
  if (lidars.empty()) throw std::invalid_argument("ray-cast visibility: no lidar to cast from");
  std::vector<std::uint8_t> visible(gt_points.size(), 0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3f& p : gt_points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  if (!(hi.x() >= lo.x())) return visible;
  double voxel = params.voxel_m;
  Eigen::Vector3i dims;
  for (;;) {
    dims = ((hi - lo) / voxel).array().floor().cast<int>() + 1;
    if (double(dims.x()) * dims.y() * dims.z() <= double(params.max_voxels)) break;
    voxel *= 1.25;  // a huge scene: coarser voxels rather than gigabytes of bits
  }
  VoxelBits occupied(lo, dims, voxel);
  std::vector<std::size_t> point_voxel(gt_points.size(), std::numeric_limits<std::size_t>::max());
  for (std::size_t i = 0; i < gt_points.size(); ++i) {
    if (!gt_points[i].allFinite()) continue;
    point_voxel[i] = occupied.index(occupied.voxel_of(gt_points[i].cast<double>()).cwiseMin(dims - Eigen::Vector3i::Ones()));
    occupied.set(point_voxel[i]);
  }
  VoxelBits seen(lo, dims, voxel);
  const int azimuths = std::max(1, static_cast<int>(std::lround(360.0 / params.azimuth_step_deg)));
  for (const Pose3d& T : T_map_base) {
    for (const LidarBeams& lidar : lidars) {
      const Pose3d T_map_lidar = T * lidar.T_base_lidar;
      const Eigen::Matrix3d R = T_map_lidar.rotation_matrix();
      const Eigen::Vector3d origin = T_map_lidar.translation();
      for (double elevation : lidar.elevation_rad) {
        const double ce = std::cos(elevation), se = std::sin(elevation);
        for (int k = 0; k < azimuths; ++k) {
          const double az = 2 * std::numbers::pi * k / azimuths;
          const Eigen::Vector3d dir = R * Eigen::Vector3d(ce * std::cos(az), ce * std::sin(az), se);
          std::size_t hit = 0;
          if (first_hit(occupied, origin, dir, lidar.min_range_m, lidar.max_range_m, hit)) seen.set(hit);
        }
      }
    }
  }
  for (std::size_t i = 0; i < gt_points.size(); ++i) {
    if (point_voxel[i] != std::numeric_limits<std::size_t>::max() && seen.test(point_voxel[i])) visible[i] = 1;
  }
  return visible;
}

}  // namespace armap::eval
