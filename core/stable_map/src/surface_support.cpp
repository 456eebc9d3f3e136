#include "armap/stable_map/surface_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "armap/stable_map/voxel_index.hpp"

namespace armap::stable_map {
namespace {

enum class Plane { kNone, kLevel, kOther };

// Whether c lies on the plane that the support points form (see keep_supported), and whether that
// plane is level (its normal within support_level_deg of the map's z axis).
Plane support_plane(const Eigen::Vector3f& c, const std::vector<Eigen::Vector3d>& support, const FusionParams& params) {
  if (support.size() < params.support_min_voxels) return Plane::kNone;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : support) mean += q;
  mean /= static_cast<double>(support.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& q : support) cov += (q - mean) * (q - mean).transpose();
  cov /= static_cast<double>(support.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);  // closed form for 3 x 3, ascending eigenvalues: the fit is most of the support's time
  const double thickness = std::sqrt(std::max(eig.eigenvalues()(0), 0.0));
  const double spread = std::sqrt(std::max(eig.eigenvalues()(1), 0.0));
  if (thickness > params.support_max_thickness_m || spread < 2.0 * params.support_max_thickness_m) return Plane::kNone;
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);
  if (std::abs(normal.dot(c.cast<double>() - mean)) > params.support_max_offset_m) return Plane::kNone;
  const double level_cos = std::cos(params.support_level_deg * std::numbers::pi / 180.0);
  return params.support_level_deg > 0.0 && std::abs(normal.z()) >= level_cos ? Plane::kLevel : Plane::kOther;
}

// A plane supports when it is level (people are upright: nothing of them is a level plane) or its
// voxels were hit over at least support_min_span_scans scans.
bool supports(Plane plane, std::uint32_t span_scans, const FusionParams& params) {
  return plane == Plane::kLevel || (plane == Plane::kOther && span_scans >= params.support_min_span_scans);
}

std::uint32_t first_scan(const MapPoint& p) { return static_cast<std::uint32_t>(p.first_seen >> 32); }

// The scans over which a set of voxels was hit.
struct Span {
  std::uint32_t first, last;
  void add(const MapPoint& p) {
    first = std::min(first, first_scan(p));
    last = std::max(last, p.last_scan);
  }
  std::uint32_t scans() const { return last - first; }
};

// The map's points bucketed by 8^3-voxel block, each bucket contiguous: a candidate's (2 r + 1)^3
// neighbourhood touches 1-2 blocks an axis (r <= 4), so a few lookups and a scan of nearby points
// replace (2 r + 1)^3 hash lookups (campus, 180 s: the support took 60 s of one core that way).
class BlockBuckets {
 public:
  static constexpr int kBlock = 8;
  BlockBuckets(const std::vector<MapPoint>& map, float inv_voxel) {
    cells_.resize(map.size());
    std::vector<std::pair<VoxelKey, std::uint32_t>> order(map.size());
    for (std::size_t i = 0; i < map.size(); ++i) {
      cells_[i] = cell_of(map[i].p, inv_voxel);
      order[i] = {block_key(cells_[i]), static_cast<std::uint32_t>(i)};
    }
    std::sort(order.begin(), order.end());
    points_.reserve(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (k == 0 || order[k].first != order[k - 1].first) {
        index_.insert(order[k].first, static_cast<std::uint32_t>(begin_.size()));
        begin_.push_back(static_cast<std::uint32_t>(k));
      }
      points_.push_back(order[k].second);
    }
    begin_.push_back(static_cast<std::uint32_t>(order.size()));
  }
  const Eigen::Vector3i& cell(std::size_t i) const { return cells_[i]; }
  // Calls f(j) for every point j whose cell is within r (Chebyshev) of c, in a fixed order.
  template <typename F>
  void for_each_near(const Eigen::Vector3i& c, int r, F&& f) const {
    const Eigen::Vector3i lo = block_of(c - Eigen::Vector3i::Constant(r)), hi = block_of(c + Eigen::Vector3i::Constant(r));
    for (int bz = lo.z(); bz <= hi.z(); ++bz) {
      for (int by = lo.y(); by <= hi.y(); ++by) {
        for (int bx = lo.x(); bx <= hi.x(); ++bx) {
          const std::uint32_t b = index_.find(key_of(Eigen::Vector3i(bx, by, bz)));
          if (b == kNoIndex) continue;
          for (std::uint32_t k = begin_[b]; k < begin_[b + 1]; ++k) {
            const std::uint32_t j = points_[k];
            if ((cells_[j] - c).cwiseAbs().maxCoeff() <= r) f(j);
          }
        }
      }
    }
  }
  static Eigen::Vector3i block_of(const Eigen::Vector3i& c) {
    return {c.x() >> 3, c.y() >> 3, c.z() >> 3};  // arithmetic shift: floor division by 8
  }
  static VoxelKey block_key(const Eigen::Vector3i& c) { return key_of(block_of(c)); }

 private:
  std::vector<Eigen::Vector3i> cells_;
  VoxelIndex index_;                 // block key -> bucket number
  std::vector<std::uint32_t> begin_;  // bucket b is points_[begin_[b], begin_[b + 1])
  std::vector<std::uint32_t> points_;
};

}  // namespace

void keep_supported(std::vector<MapPoint>& map, const FusionParams& params, const RangeRunner& run) {
  const auto inv_voxel = static_cast<float>(1.0 / params.voxel_m);
  const auto r = static_cast<int>(params.support_radius_voxels);
  const BlockBuckets buckets(map, inv_voxel);
  // supported[i]: point i is output and supports others (output for its count, or supported in an
  // earlier pass). Each pass asks only the previous passes' verdicts, so the result does not
  // depend on the order (or the threads) the points are visited in. A later pass asks again only
  // the candidates near a point the previous pass supported (the others' inputs did not change).
  std::vector<char> supported(map.size()), ask(map.size()), newly(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    supported[i] = !map[i].low_count;
    ask[i] = map[i].low_count;
  }
  const auto decide = [&](std::size_t begin, std::size_t end) {
    std::vector<Eigen::Vector3d> trusted, all;
    for (std::size_t i = begin; i < end; ++i) {
      newly[i] = 0;
      if (!ask[i]) continue;
      trusted.clear();
      all.clear();
      Span trusted_span{first_scan(map[i]), map[i].last_scan}, all_span = trusted_span;
      buckets.for_each_near(buckets.cell(i), r, [&](std::uint32_t n) {
        if (n == i) return;
        const Eigen::Vector3d q = map[n].p.cast<double>();
        all.push_back(q);
        all_span.add(map[n]);
        if (supported[n]) {
          trusted.push_back(q);
          trusted_span.add(map[n]);
        }
      });
      newly[i] = supports(support_plane(map[i].p, trusted, params), trusted_span.scans(), params) ||
                 (all.size() > trusted.size() && supports(support_plane(map[i].p, all, params), all_span.scans(), params));
    }
  };
  for (std::uint32_t pass = 0; pass < params.support_passes; ++pass) {
    if (run) {
      run(map.size(), decide);
    } else {
      decide(0, map.size());
    }
    std::fill(ask.begin(), ask.end(), 0);
    bool any = false;
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (!newly[i]) continue;
      supported[i] = 1;
      any = true;
    }
    if (!any) break;
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (newly[i]) buckets.for_each_near(buckets.cell(i), r, [&](std::uint32_t n) { ask[n] = !supported[n]; });
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (supported[i]) map[kept++] = map[i];
  }
  map.resize(kept);
}

}  // namespace armap::stable_map
