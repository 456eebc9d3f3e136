#include "armap/stable_map/surface_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>

#include <Eigen/Eigenvalues>

#include "armap/stable_map/voxel_index.hpp"
#include "armap/stable_map/walk_floor.hpp"
#include "point_buckets.hpp"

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

// How a plane supports: level (people are upright: nothing of them is a level plane), high
// (above people's height over the floor under the walk), or with its voxels hit over at least
// support_min_span_scans scans.
enum class Support { kNone, kLevel, kHigh, kSeenAgain };

Support support_of(Plane plane, std::uint32_t span_scans, bool high, const FusionParams& params) {
  if (plane == Plane::kLevel) return Support::kLevel;
  if (plane != Plane::kOther) return Support::kNone;
  if (span_scans >= params.support_min_span_scans) return Support::kSeenAgain;
  return high ? Support::kHigh : Support::kNone;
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

// A candidate's (2 r + 1)^3 neighbourhood asks the 8^3-voxel blocks it touches (1-2 an axis for
// r <= 4) and scans their points, instead of (2 r + 1)^3 hash lookups (campus, 180 s: the support
// took 60 s of one core that way).
class Neighbourhoods {
 public:
  Neighbourhoods(const std::vector<MapPoint>& map, float inv_voxel)
      : cells_(cells_of(map, inv_voxel)), buckets_(blocks_of(cells_)) {}
  // Calls f(j) for every point j whose cell is within r (Chebyshev) of point i's, in a fixed order.
  template <typename F>
  void for_each_near(std::size_t i, int r, F&& f) const {
    const Eigen::Vector3i& c = cells_[i];
    buckets_.for_each_in(block_of(c - Eigen::Vector3i::Constant(r)), block_of(c + Eigen::Vector3i::Constant(r)),
                          [&](std::uint32_t j) {
                            if ((cells_[j] - c).cwiseAbs().maxCoeff() <= r) f(j);
                          });
  }

 private:
  static Eigen::Vector3i block_of(const Eigen::Vector3i& c) {
    return {c.x() >> 3, c.y() >> 3, c.z() >> 3};  // arithmetic shift: floor division by 8
  }
  static std::vector<Eigen::Vector3i> cells_of(const std::vector<MapPoint>& map, float inv_voxel) {
    std::vector<Eigen::Vector3i> cells;
    cells.reserve(map.size());
    for (const MapPoint& m : map) cells.push_back(cell_of(m.p, inv_voxel));  // a centroid lies in its voxel
    return cells;
  }
  static std::vector<Eigen::Vector3i> blocks_of(const std::vector<Eigen::Vector3i>& cells) {
    std::vector<Eigen::Vector3i> blocks;
    blocks.reserve(cells.size());
    for (const Eigen::Vector3i& c : cells) blocks.push_back(block_of(c));
    return blocks;
  }
  std::vector<Eigen::Vector3i> cells_;
  PointBuckets buckets_;
};

}  // namespace

SupportReport keep_supported(std::vector<MapPoint>& map, const FusionParams& params, std::span<const Eigen::Vector3f> walk,
                             const RangeRunner& run) {
  const auto inv_voxel = static_cast<float>(1.0 / params.voxel_m);
  const auto r = static_cast<int>(params.support_radius_voxels);
  const Neighbourhoods near(map, inv_voxel);
  SupportReport report;
  const bool height_rule = params.support_people_height_m > 0.0 && !walk.empty();
  const WalkFloor floor = height_rule ? WalkFloor(walk, map, params.voxel_m) : WalkFloor();
  report.walk_stations = floor.stations();
  report.floor_stations = floor.stations_with_floor();
  report.sensor_height_m = floor.median_sensor_height_m();
  const auto people_height = static_cast<float>(params.support_people_height_m);
  const auto high = [&](const Eigen::Vector3f& p) {
    if (!height_rule) return false;
    const std::optional<float> h = floor.height_above_floor(p);
    return h && *h > people_height;
  };
  // supported[i]: point i is output and supports others (output for its count, or supported in an
  // earlier pass). Each pass asks only the previous passes' verdicts, so the result does not
  // depend on the order (or the threads) the points are visited in. A later pass asks again only
  // the candidates near a point the previous pass supported (the others' inputs did not change).
  // newly[i]: the Support that kept point i in this pass (kNone, 0: none).
  std::vector<char> supported(map.size()), ask(map.size()), newly(map.size()), by_height(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    supported[i] = !map[i].low_count;
    ask[i] = map[i].low_count;
    report.candidates += map[i].low_count ? 1 : 0;
  }
  const auto decide = [&](std::size_t begin, std::size_t end) {
    std::vector<Eigen::Vector3d> trusted, all;
    for (std::size_t i = begin; i < end; ++i) {
      newly[i] = 0;
      if (!ask[i]) continue;
      trusted.clear();
      all.clear();
      Span trusted_span{first_scan(map[i]), map[i].last_scan}, all_span = trusted_span;
      near.for_each_near(i, r, [&](std::uint32_t n) {
        if (n == i) return;
        const Eigen::Vector3d q = map[n].p.cast<double>();
        all.push_back(q);
        all_span.add(map[n]);
        if (supported[n]) {
          trusted.push_back(q);
          trusted_span.add(map[n]);
        }
      });
      // The height is asked once, and only of a point whose planes need it.
      std::optional<bool> is_high;
      const auto verdict = [&](const std::vector<Eigen::Vector3d>& support, const Span& span) {
        const Plane plane = support_plane(map[i].p, support, params);
        if (plane == Plane::kOther && span.scans() < params.support_min_span_scans && !is_high) is_high = high(map[i].p);
        return support_of(plane, span.scans(), is_high.value_or(false), params);
      };
      Support s = verdict(trusted, trusted_span);
      if (s == Support::kNone && all.size() > trusted.size()) s = verdict(all, all_span);
      newly[i] = static_cast<char>(s);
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
      by_height[i] = newly[i] == static_cast<char>(Support::kHigh);
      any = true;
    }
    if (!any) break;
    for (std::size_t i = 0; i < map.size(); ++i) {
      if (newly[i]) near.for_each_near(i, r, [&](std::uint32_t n) { ask[n] = !supported[n]; });
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!supported[i]) continue;
    if (map[i].low_count) {
      ++report.kept;
      report.kept_above_people += by_height[i] ? 1 : 0;
    }
    map[kept++] = map[i];
  }
  map.resize(kept);
  return report;
}

}  // namespace armap::stable_map
