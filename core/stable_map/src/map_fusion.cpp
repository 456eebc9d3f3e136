#include "armap/stable_map/map_fusion.hpp"

#include "armap/stable_map/surface_support.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

namespace armap::stable_map {
namespace {

void require(bool ok, const char* field, const char* expected) {
  if (!ok) throw std::invalid_argument(std::string("FusionParams.") + field + ": expected " + expected);
}

Eigen::Vector3f view_direction(const std::array<std::int8_t, 3>& q) {
  const Eigen::Vector3f v(static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2]));
  const float n = v.norm();
  return n > 0.0f ? Eigen::Vector3f(v / n) : Eigen::Vector3f::Zero();
}

}  // namespace

void validate(const FusionParams& p) {
  require(std::isfinite(p.voxel_m) && p.voxel_m >= 0.005 && p.voxel_m <= 10.0, "voxel_m", "0.005..10 m");
  require(std::isfinite(p.stitch_grid_m) && (p.stitch_grid_m == 0.0 || (p.stitch_grid_m >= 0.005 && p.stitch_grid_m <= 10.0)),
          "stitch_grid_m", "0 or 0.005..10 m");
  require(std::isfinite(p.free_margin_m) && p.free_margin_m >= 0.0 && p.free_margin_m <= 100.0, "free_margin_m",
          "0..100 m");
  require(std::isfinite(p.free_margin_per_m) && p.free_margin_per_m >= 0.0 && p.free_margin_per_m < 1.0,
          "free_margin_per_m", "0..1 (m per m of ray)");
  require(std::isfinite(p.free_radius_m) && p.free_radius_m >= 0.0 && p.free_radius_m <= 10.0, "free_radius_m",
          "0..10 m");
  require(p.free_min_scans >= 1, "free_min_scans", ">= 1");
  require(p.ray_every >= 1, "ray_every", ">= 1");
  require(p.ray_scan_every >= 1, "ray_scan_every", ">= 1");
  require(p.max_voxels >= 1 && p.max_voxels < kNoIndex, "max_voxels", "1..2^32-2");
  require(p.policy == Policy::kStitch || p.policy == Policy::kLoam || p.policy == Policy::kStable, "policy",
          "stitch, loam or stable");
  require(p.count_unit == CountUnit::kPoints || p.count_unit == CountUnit::kScans, "count_unit", "points or scans");
  require(p.partitions >= 1 && p.partitions <= 64, "partitions", "1..64");
  require(p.partition < p.partitions, "partition", "below partitions");
  require(p.partition_slab_voxels >= 2, "partition_slab_voxels", ">= 2 (wider than the one-voxel margin)");
  require(p.partitions == 1 || p.policy != Policy::kStitch, "partitions", "1 for stitch");
  require(p.support_radius_voxels <= 8, "support_radius_voxels", "0 (off) .. 8");
  require(p.support_passes >= 1 && p.support_passes <= 16, "support_passes", "1..16");
  require(p.support_min_span_scans <= 1'000'000, "support_min_span_scans", "0 (never) .. 1000000");
  require(std::isfinite(p.support_level_deg) && p.support_level_deg >= 0.0 && p.support_level_deg < 90.0,
          "support_level_deg", "0 (none) .. 90 deg");
  require(std::isfinite(p.support_people_height_m) && p.support_people_height_m >= 0.0 && p.support_people_height_m <= 100.0,
          "support_people_height_m", "0 (off) .. 100 m");
  require(p.support_min_voxels >= 3, "support_min_voxels", ">= 3 (a plane)");
  require(std::isfinite(p.support_max_thickness_m) && p.support_max_thickness_m > 0.0 && p.support_max_thickness_m <= 1.0,
          "support_max_thickness_m", "0..1 m");
  require(std::isfinite(p.support_max_offset_m) && p.support_max_offset_m > 0.0 && p.support_max_offset_m <= 1.0,
          "support_max_offset_m", "0..1 m");
}

const char* policy_name(Policy policy) {
  switch (policy) {
    case Policy::kStitch: return "stitch";
    case Policy::kLoam: return "loam";
    case Policy::kStable: return "stable";
  }
  return "?";
}

const char* count_unit_name(CountUnit unit) { return unit == CountUnit::kPoints ? "points" : "scans"; }

MapFusion::MapFusion(const FusionParams& params) : params_(params) {
  validate(params_);
  const double cell = params_.policy == Policy::kStitch ? params_.stitch_grid_m : params_.voxel_m;
  inv_voxel_ = cell > 0.0 ? static_cast<float>(1.0 / cell) : 0.0f;
}

void MapFusion::add_scan(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> origins) {
  if (origins.size() > 1 && origins.size() != points.size()) {
    throw std::invalid_argument("MapFusion::add_scan: origins must hold 0, 1 or points.size() entries");
  }
  ++scan_number_;
  ++stats_.scans;
  stats_.points_in += points.size();
  record_walk(origins);
  if (params_.policy == Policy::kStitch) {
    add_stitch(points);
    return;
  }
  add_voxels(points, origins);
  if (params_.policy == Policy::kStable && params_.free_space && !origins.empty()) cast_rays(points, origins);
}

// The sweep's mean origin, from at most 64 of its origins evenly spread (per-point origins move
// by centimetres within a sweep; the floor under the walk needs no more).
void MapFusion::record_walk(std::span<const Eigen::Vector3f> origins) {
  if (origins.empty()) return;
  const std::size_t step = std::max<std::size_t>(1, origins.size() / 64);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < origins.size(); i += step) {
    if (!origins[i].allFinite()) continue;
    sum += origins[i].cast<double>();
    ++n;
  }
  if (n > 0) walk_.push_back((sum / static_cast<double>(n)).cast<float>());
}

void MapFusion::add_stitch(std::span<const Eigen::Vector3f> points) {
  for (const Eigen::Vector3f& p : points) {
    if (!acceptable_point(p)) {
      ++stats_.points_rejected;
      continue;
    }
    if (inv_voxel_ == 0.0f) {
      stitched_.push_back(p);
      continue;
    }
    const VoxelKey key = key_of(cell_of(p, inv_voxel_));
    if (index_.find(key) != kNoIndex) continue;
    if (stitched_.size() >= params_.max_voxels) {
      ++stats_.points_dropped;
      continue;
    }
    index_.insert(key, static_cast<std::uint32_t>(stitched_.size()));
    stitched_.push_back(p);
  }
}

void MapFusion::add_voxels(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> origins) {
  // Sum the scan's points per voxel first (eq. 8 weighs the scan's points in a voxel together), each
  // sum in point order so that every run forms it the same way; consecutive points often share a
  // voxel, so the last key is remembered.
  sums_.clear();
  VoxelKey last_key = ~VoxelKey{0};
  std::uint32_t last_voxel = kNoIndex;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!acceptable_point(p)) {
      ++stats_.points_rejected;
      continue;
    }
    const Eigen::Vector3i cell = cell_of(p, inv_voxel_);
    const VoxelKey key = key_of(cell);
    std::uint32_t vi = last_voxel;
    if (key != last_key) {
      const int owns = ownership(cell);
      if (owns < 0) continue;  // another partition's
      vi = blocks_.voxel(cell);
      if (vi == kNoIndex) {
        if (voxels_.size() >= params_.max_voxels) {
          ++stats_.points_dropped;
          continue;
        }
        vi = static_cast<std::uint32_t>(voxels_.size());
        voxels_.push_back(Voxel{p, 0, 0, 0, 0, 0, 0, 0, {}, owns == 1,
                                (static_cast<std::uint64_t>(scan_number_) << 32) | static_cast<std::uint64_t>(i)});
        blocks_.set(cell, vi);
      }
      last_key = key;
      last_voxel = vi;
    }
    Voxel& v = voxels_[vi];
    if (v.last_hit_scan != scan_number_) {
      v.last_hit_scan = scan_number_;
      v.slot = static_cast<std::uint32_t>(sums_.size());
      sums_.push_back({vi, 0, Eigen::Vector3d::Zero()});
      if (!origins.empty()) {  // the scan's first point in the voxel says where the sensor was
        const Eigen::Vector3f& o = origins.size() == 1 ? origins[0] : origins[i];
        const Eigen::Vector3f to_sensor = o - p;
        const float len = to_sensor.norm();
        if (acceptable_point(o) && len > 0.0f) {
          for (int a = 0; a < 3; ++a) v.view[a] = static_cast<std::int8_t>(std::lround(127.0f * to_sensor[a] / len));
        }
      }
    }
    ScanSum& s = sums_[v.slot];
    s.sum += p.cast<double>();
    ++s.n;
  }
  for (const ScanSum& s : sums_) {
    Voxel& v = voxels_[s.voxel];
    const auto n = static_cast<double>(s.n);
    const Eigen::Vector3d c = v.c.cast<double>();
    if (v.points == 0) {
      v.c = (s.sum / n).cast<float>();  // a new voxel: the centroid of its first points (both equations)
    } else if (params_.policy == Policy::kLoam) {
      v.c = ((c + s.sum) / (1.0 + n)).cast<float>();  // eq. 8
    } else {
      const auto N = static_cast<double>(v.points);
      v.c = ((N * c + s.sum) / (N + n)).cast<float>();  // eq. 9
    }
    v.points += s.n;  // eq. 10
    ++v.scans;
    v.free_since_hit = 0;
  }
}

int MapFusion::slab_of(int x) const {
  const int w = params_.partition_slab_voxels;
  return x >= 0 ? x / w : -((-x - 1) / w) - 1;  // floor division
}

bool MapFusion::owns_slab(int x) const {
  const auto n = static_cast<int>(params_.partitions);
  return static_cast<std::uint32_t>(((slab_of(x) % n) + n) % n) == params_.partition;
}

int MapFusion::ownership(const Eigen::Vector3i& cell) const {
  if (params_.partitions == 1) return 1;
  if (owns_slab(cell.x())) return 1;
  return owns_slab(cell.x() - 1) || owns_slab(cell.x() + 1) ? 0 : -1;
}

std::vector<MapPoint> merge_partitions(std::span<const std::vector<MapPoint>> outputs, const FusionParams& params,
                                       std::span<const Eigen::Vector3f> walk, const RangeRunner& run,
                                       SupportReport* report) {
  std::size_t total = 0;
  for (const auto& o : outputs) total += o.size();
  // Each partition's output is already in first_seen order, and first_seen is unique per voxel:
  // merged pairwise in linear time (a sort of the outdoor walk's 15 M candidates took seconds).
  const auto earlier = [](const MapPoint& a, const MapPoint& b) { return a.first_seen < b.first_seen; };
  std::vector<MapPoint> merged;
  merged.reserve(total);
  if (outputs.size() == 2) {  // armap-map on two cores: one merge, no intermediate
    std::merge(outputs[0].begin(), outputs[0].end(), outputs[1].begin(), outputs[1].end(), std::back_inserter(merged), earlier);
  } else {
    std::vector<MapPoint> both;
    for (const auto& o : outputs) {
      both.clear();
      both.reserve(merged.size() + o.size());
      std::merge(merged.begin(), merged.end(), o.begin(), o.end(), std::back_inserter(both), earlier);
      merged.swap(both);
    }
  }
  if (surface_support_on(params)) {
    const SupportReport r = keep_supported(merged, params, walk, run);
    if (report != nullptr) *report = r;
  }
  return merged;
}

// DUFOMap's inflation of the hits: a ray that passes next to what this scan hit is grazing a surface
// (a wall far down a corridor, the silhouette of a box), not seeing through it. Asked only of a voxel
// a ray is about to count against, which is rare, instead of marking the neighbourhood of every hit.
bool MapFusion::next_to_a_hit(Voxel& v, const Eigen::Vector3i& cell) {
  if (v.last_near_scan == scan_number_) return true;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const std::uint32_t n = blocks_.voxel(Eigen::Vector3i(cell.x() + dx, cell.y() + dy, cell.z() + dz));
        if (n != kNoIndex && voxels_[n].last_hit_scan == scan_number_) {
          v.last_near_scan = scan_number_;
          return true;
        }
      }
    }
  }
  return false;
}

void MapFusion::cast_rays(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> origins) {
  if ((scan_number_ - 1) % params_.ray_scan_every != 0) return;
  const bool one_origin = origins.size() == 1;
  // The first ray rotates with the scan so that every point index (ring, azimuth) gets its turn.
  const std::size_t first = ((scan_number_ - 1) / params_.ray_scan_every) % params_.ray_every;
  for (std::size_t i = first; i < points.size(); i += params_.ray_every) {
    const Eigen::Vector3f& o = one_origin ? origins[0] : origins[i];
    if (!acceptable_point(points[i]) || !acceptable_point(o)) continue;
    cast_ray(o, points[i]);
  }
}

// Amanatides & Woo's voxel walk from o to the point free_margin_m short of p, jumping over the 8^3
// blocks that hold no voxel.
void MapFusion::cast_ray(const Eigen::Vector3f& o, const Eigen::Vector3f& p) {
  const Eigen::Vector3f d = p - o;
  const float len = d.norm();
  const float margin = static_cast<float>(params_.free_margin_m) + static_cast<float>(params_.free_margin_per_m) * len;
  if (!(len > margin)) return;
  ++stats_.rays_cast;
  const Eigen::Vector3f dir = d / len;
  const auto radius2 = static_cast<float>(params_.free_radius_m * params_.free_radius_m);
  const float t_end = (len - margin) * inv_voxel_;  // in voxel units
  const Eigen::Vector3f start = o * inv_voxel_;
  Eigen::Vector3i cell = start.array().floor().cast<int>();
  const VoxelKey end_key = key_of(cell_of(p, inv_voxel_));
  Eigen::Vector3i step;
  Eigen::Vector3f t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0f) {
      step[a] = 1;
      t_delta[a] = 1.0f / dir[a];
      t_max[a] = (static_cast<float>(cell[a]) + 1.0f - start[a]) * t_delta[a];
    } else if (dir[a] < 0.0f) {
      step[a] = -1;
      t_delta[a] = -1.0f / dir[a];
      t_max[a] = (start[a] - static_cast<float>(cell[a])) * t_delta[a];
    } else {
      step[a] = 0;
      t_delta[a] = t_max[a] = std::numeric_limits<float>::infinity();
    }
  }
  Eigen::Vector3i block = OccupancyBlocks::block_of(cell);
  const OccupancyBlocks::Bits* bits = blocks_.find(block);
  const bool partitioned = params_.partitions > 1;
  for (float t = 0.0f; t < t_end;) {
    if (partitioned && !owns_slab(cell.x())) {
      // Another partition's slab: nothing of this one's is there but margin voxels, which are
      // never output, so the ray jumps to where it leaves the slab along x.
      if (step.x() == 0) return;
      const int slab = slab_of(cell.x());
      const int face = (step.x() > 0 ? slab + 1 : slab) * params_.partition_slab_voxels;
      const float t_exit = (static_cast<float>(face) - start.x()) * (static_cast<float>(step.x()) * t_delta.x());
      if (!(t_exit < t_end)) return;
      const Eigen::Vector3f q = start + dir * t_exit;
      for (int a = 1; a < 3; ++a) cell[a] = static_cast<int>(std::floor(q[a]));
      cell.x() = step.x() > 0 ? face : face - 1;
      for (int a = 0; a < 3; ++a) {
        if (step[a] > 0) t_max[a] = (static_cast<float>(cell[a]) + 1.0f - start[a]) * t_delta[a];
        if (step[a] < 0) t_max[a] = (start[a] - static_cast<float>(cell[a])) * t_delta[a];
      }
      t = t_exit;
      block = OccupancyBlocks::block_of(cell);
      bits = blocks_.find(block);
      continue;
    }
    const Eigen::Vector3i b = OccupancyBlocks::block_of(cell);
    if (b != block) {
      block = b;
      bits = blocks_.find(block);
    }
    if (bits == nullptr) {
      // No voxel in this block: continue from where the ray leaves it.
      float t_exit = std::numeric_limits<float>::infinity();
      int axis = 0;
      for (int a = 0; a < 3; ++a) {
        if (step[a] == 0) continue;
        const int face = step[a] > 0 ? (block[a] + 1) * OccupancyBlocks::kSide : block[a] * OccupancyBlocks::kSide;
        const float ta = (static_cast<float>(face) - start[a]) * (static_cast<float>(step[a]) * t_delta[a]);
        if (ta < t_exit) {
          t_exit = ta;
          axis = a;
        }
      }
      if (!(t_exit < t_end)) return;
      ++stats_.block_skips;
      const Eigen::Vector3f q = start + dir * t_exit;
      for (int a = 0; a < 3; ++a) {
        const int lo = block[a] * OccupancyBlocks::kSide;
        cell[a] = std::clamp(static_cast<int>(std::floor(q[a])), lo, lo + OccupancyBlocks::kSide - 1);
      }
      cell[axis] = step[axis] > 0 ? (block[axis] + 1) * OccupancyBlocks::kSide : block[axis] * OccupancyBlocks::kSide - 1;
      for (int a = 0; a < 3; ++a) {
        if (step[a] > 0) t_max[a] = (static_cast<float>(cell[a]) + 1.0f - start[a]) * t_delta[a];
        if (step[a] < 0) t_max[a] = (start[a] - static_cast<float>(cell[a])) * t_delta[a];
      }
      t = t_exit;
      continue;
    }
    ++stats_.ray_steps;
    const unsigned bit = OccupancyBlocks::bit_of(cell);
    if (OccupancyBlocks::test(*bits, bit)) {
      if (key_of(cell) == end_key) return;
      Voxel& v = voxels_[blocks_.voxel_of_set_bit(*bits, bit)];
      if (v.last_hit_scan != scan_number_ && v.last_free_scan != scan_number_ &&
          (radius2 == 0.0f || Eigen::Vector3f(v.c - o).cross(dir).squaredNorm() <= radius2) &&
          (!params_.free_inflate || !next_to_a_hit(v, cell))) {
        v.last_free_scan = scan_number_;
        ++v.free_since_hit;
      }
    }
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    t = t_max[a];
    t_max[a] += t_delta[a];
    cell[a] += step[a];
  }
}

bool MapFusion::alive(const Voxel& v) const {
  return v.scans > 0 && (!params_.free_space || v.free_since_hit < params_.free_min_scans);
}

bool MapFusion::counted(const Voxel& v) const {
  const std::uint32_t n = params_.count_unit == CountUnit::kPoints ? v.points : v.scans;
  return alive(v) && n > params_.tau;
}

std::vector<MapPoint> MapFusion::output() const {
  std::vector<MapPoint> out;
  if (params_.policy == Policy::kStitch) {
    out.reserve(stitched_.size());
    for (const Eigen::Vector3f& p : stitched_) out.push_back({p, 1, 1, Eigen::Vector3f::Zero()});
    return out;
  }
  const bool stable = params_.policy == Policy::kStable;
  const bool support = surface_support_on(params_);
  for (const Voxel& v : voxels_) {
    if (!v.owned) continue;
    const bool low_count = stable && !counted(v);
    if (low_count && !(support && alive(v))) continue;
    out.push_back({v.c, v.points, v.scans, view_direction(v.view), v.first_seen, low_count, v.last_hit_scan});
  }
  // One instance decides here; partitions leave it to merge_partitions, which sees every neighbour.
  if (support && params_.partitions == 1) support_report_ = keep_supported(out, params_, walk_);
  return out;
}

bool MapFusion::keeps(const Eigen::Vector3f& p) const {
  if (!acceptable_point(p)) return false;
  if (params_.policy == Policy::kStitch && inv_voxel_ == 0.0f) return true;
  const Eigen::Vector3i cell = cell_of(p, inv_voxel_);
  const VoxelKey key = key_of(cell);
  const std::uint32_t i = params_.policy == Policy::kStitch ? index_.find(key) : blocks_.voxel(cell);
  if (i == kNoIndex) return false;
  if (params_.policy != Policy::kStable) return true;
  const Voxel& v = voxels_[i];
  if (counted(v)) return true;
  if (!surface_support_on(params_) || !alive(v)) return false;
  if (supported_scan_ != scan_number_ || scan_number_ == 0) {
    supported_ = VoxelIndex{};
    std::uint32_t n = 0;
    for (const MapPoint& m : output()) {
      if (!m.low_count) continue;
      const VoxelKey k = key_of(cell_of(m.p, inv_voxel_));
      if (supported_.find(k) == kNoIndex) supported_.insert(k, n++);
    }
    supported_scan_ = scan_number_;
  }
  return supported_.find(key) != kNoIndex;
}

std::optional<MapPoint> MapFusion::voxel_at(const Eigen::Vector3f& p) const {
  if (params_.policy == Policy::kStitch || !acceptable_point(p)) return std::nullopt;
  const std::uint32_t i = blocks_.voxel(cell_of(p, inv_voxel_));
  if (i == kNoIndex) return std::nullopt;
  const Voxel& v = voxels_[i];
  return MapPoint{v.c, v.points, v.scans, view_direction(v.view), v.first_seen,
                  params_.policy == Policy::kStable && !counted(v), v.last_hit_scan};
}

std::size_t MapFusion::bytes() const {
  return voxels_.capacity() * sizeof(Voxel) + index_.bytes() + blocks_.bytes() +
         stitched_.capacity() * sizeof(Eigen::Vector3f) + sums_.capacity() * sizeof(ScanSum);
}

}  // namespace armap::stable_map
