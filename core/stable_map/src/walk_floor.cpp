#include "armap/stable_map/walk_floor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

#include "armap/stable_map/voxel_index.hpp"
#include "point_buckets.hpp"

namespace armap::stable_map {
namespace {

constexpr float kStationCellM = 2.0f;  // the stations' lookup grid: a few stations a cell

Eigen::Vector3i station_cell(const Eigen::Vector3f& p) { return cell_of(p, 1.0f / kStationCellM); }

// The voxel grid's cell of p in x and y, one column over every height.
Eigen::Vector3i column_cell(const Eigen::Vector3f& p, float cell) {
  Eigen::Vector3i c = cell_of(p, 1.0f / cell);
  c.z() = 0;
  return c;
}

// Every `spacing` metres of walk (the first position, then each one that far from the last kept),
// positions the maps would not accept left out.
std::vector<Eigen::Vector3f> thin_walk(std::span<const Eigen::Vector3f> walk, double spacing) {
  std::vector<Eigen::Vector3f> kept;
  for (const Eigen::Vector3f& p : walk) {
    // Outside the maps' coordinate range a position has no cell (a float that large has no int).
    if (!acceptable_point(p)) continue;
    if (kept.empty() || static_cast<double>((p - kept.back()).norm()) >= spacing) kept.push_back(p);
  }
  return kept;
}

}  // namespace

WalkFloor::WalkFloor(std::span<const Eigen::Vector3f> walk, std::span<const MapPoint> map, double voxel_m,
                     const WalkFloorParams& params) {
  const std::vector<Eigen::Vector3f> stations = thin_walk(walk, params.station_spacing_m);
  stations_asked_ = stations.size();
  if (stations.empty() || map.empty() || !(voxel_m > 0.0)) return;
  // The well-seen voxels in columns of radius_m, so a station asks the 3 x 3 columns around it.
  const auto column = static_cast<float>(params.radius_m);
  std::vector<Eigen::Vector3i> column_of(map.size());
  std::vector<char> use(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    column_of[i] = column_cell(map[i].p, column);
    use[i] = !map[i].low_count;
  }
  const PointBuckets columns(column_of, use);
  const auto radius_sq = static_cast<float>(params.radius_m * params.radius_m);
  const auto bin_m = static_cast<float>(voxel_m);
  std::vector<double> sensor_heights;
  std::map<int, std::uint32_t> bins;  // ordered: the lower bin wins a tie
  std::vector<float> heights;
  for (const Eigen::Vector3f& s : stations) {
    bins.clear();
    heights.clear();
    const Eigen::Vector3i c = column_cell(s, column);
    columns.for_each_in(c - Eigen::Vector3i(1, 1, 0), c + Eigen::Vector3i(1, 1, 0), [&](std::uint32_t j) {
      const Eigen::Vector3f& q = map[j].p;
      const float below = s.z() - q.z();
      if ((q.head<2>() - s.head<2>()).squaredNorm() > radius_sq) return;
      if (below < static_cast<float>(params.min_below_m) || below > static_cast<float>(params.max_below_m)) return;
      ++bins[static_cast<int>(std::floor(q.z() / bin_m))];
      heights.push_back(q.z());
    });
    std::uint32_t best = 0;
    int best_bin = 0;
    for (const auto& [bin, n] : bins) {
      if (n > best) {
        best = n;
        best_bin = bin;
      }
    }
    if (best < params.min_voxels) continue;
    // The floor's height: the mean of the voxels in its bin and the two beside it (a level floor
    // straddles a bin border as often as not).
    double sum = 0.0;
    std::size_t n = 0;
    for (const float z : heights) {
      if (std::abs(static_cast<int>(std::floor(z / bin_m)) - best_bin) > 1) continue;
      sum += static_cast<double>(z);
      ++n;
    }
    const auto floor_z = static_cast<float>(sum / static_cast<double>(n));
    station_.push_back(s);
    floor_z_.push_back(floor_z);
    sensor_heights.push_back(static_cast<double>(s.z() - floor_z));
  }
  if (!sensor_heights.empty()) {
    const auto mid = sensor_heights.begin() + static_cast<std::ptrdiff_t>(sensor_heights.size() / 2);
    std::nth_element(sensor_heights.begin(), mid, sensor_heights.end());
    median_sensor_height_m_ = *mid;
  }
  by_cell_.reserve(station_.size());
  for (std::size_t i = 0; i < station_.size(); ++i) {
    by_cell_.emplace_back(key_of(station_cell(station_[i])), static_cast<std::uint32_t>(i));
  }
  std::sort(by_cell_.begin(), by_cell_.end());
}

// The 3 x 3 x 3 cells around p's hold every station within kStationCellM of p, so a station that
// near found there is the nearest; beyond, every station is asked (a walk has a few thousand).
// Ties go to the lower station number: the answer does not depend on the order of the cells.
std::size_t WalkFloor::nearest_station(const Eigen::Vector3f& p) const {
  std::size_t best = 0;
  float best_sq = std::numeric_limits<float>::infinity();
  const auto offer = [&](std::uint32_t i) {
    const float d = (station_[i] - p).squaredNorm();
    if (d < best_sq || (d == best_sq && i < best)) {
      best_sq = d;
      best = i;
    }
  };
  if (!acceptable_point(p)) {  // beyond the grid's range (no cell): every station is a candidate
    for (std::size_t i = 0; i < station_.size(); ++i) offer(static_cast<std::uint32_t>(i));
    return best;
  }
  const Eigen::Vector3i c = station_cell(p);
  for (int x = c.x() - 1; x <= c.x() + 1; ++x) {
    for (int y = c.y() - 1; y <= c.y() + 1; ++y) {
      for (int z = c.z() - 1; z <= c.z() + 1; ++z) {
        const VoxelKey key = pack_key(x, y, z);
        auto it = std::lower_bound(by_cell_.begin(), by_cell_.end(), std::pair<VoxelKey, std::uint32_t>{key, 0});
        for (; it != by_cell_.end() && it->first == key; ++it) offer(it->second);
      }
    }
  }
  if (best_sq <= kStationCellM * kStationCellM) return best;
  for (std::size_t i = 0; i < station_.size(); ++i) offer(static_cast<std::uint32_t>(i));
  return best;
}

std::optional<float> WalkFloor::height_above_floor(const Eigen::Vector3f& p) const {
  if (station_.empty() || !p.allFinite()) return std::nullopt;
  return p.z() - floor_z_[nearest_station(p)];
}

}  // namespace armap::stable_map
