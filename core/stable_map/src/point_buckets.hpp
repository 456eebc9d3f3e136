// Points bucketed by an integer bucket coordinate each (a grid cell of any size), each bucket's
// points contiguous and in index order: a neighbourhood query asks a few buckets and scans their
// points instead of one hash lookup per fine cell. The one bucketing of this library's
// neighbourhood searches (the map's normals, the surface support). Deterministic: buckets are
// visited x outermost, then y, then z, and points in index order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "armap/stable_map/voxel_index.hpp"

namespace armap::stable_map {

class PointBuckets {
 public:
  // bucket_of[i]: point i's bucket; use (empty: every point) leaves out the points it marks 0.
  explicit PointBuckets(std::span<const Eigen::Vector3i> bucket_of, std::span<const char> use = {}) {
    std::vector<std::pair<VoxelKey, std::uint32_t>> keyed;
    keyed.reserve(bucket_of.size());
    for (std::size_t i = 0; i < bucket_of.size(); ++i) {
      if (use.empty() || use[i]) keyed.emplace_back(key_of(bucket_of[i]), static_cast<std::uint32_t>(i));
    }
    std::sort(keyed.begin(), keyed.end());
    points_.reserve(keyed.size());
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      if (k == 0 || keyed[k].first != keyed[k - 1].first) {
        index_.insert(keyed[k].first, static_cast<std::uint32_t>(begin_.size()));
        begin_.push_back(static_cast<std::uint32_t>(k));
      }
      points_.push_back(keyed[k].second);
    }
    begin_.push_back(static_cast<std::uint32_t>(keyed.size()));
  }

  // Calls f(j) for every point j in the buckets lo..hi (inclusive on every axis).
  template <typename F>
  void for_each_in(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, F&& f) const {
    for (int x = lo.x(); x <= hi.x(); ++x) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const std::uint32_t b = index_.find(pack_key(x, y, z));
          if (b == kNoIndex) continue;
          for (std::uint32_t k = begin_[b]; k < begin_[b + 1]; ++k) f(points_[k]);
        }
      }
    }
  }

 private:
  VoxelIndex index_;                  // bucket key -> bucket number
  std::vector<std::uint32_t> begin_;  // bucket b is points_[begin_[b], begin_[b + 1])
  std::vector<std::uint32_t> points_;
};

}  // namespace armap::stable_map
