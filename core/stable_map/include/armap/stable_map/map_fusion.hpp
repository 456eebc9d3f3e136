// Map fusion (paper IV-D): de-skewed scans already in the map frame, one scan at a time, into one
// of three maps: plain stitching, LOAM's voxel-grid update (eq. 8) or the paper's stable map
// (eq. 9-10: count-weighted centroid, only voxels with N > tau), optionally with free-space
// evidence (a voxel that later rays pass through is not static). README.md has the measured
// choices behind every default.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/types/range_runner.hpp"
#include "armap/stable_map/occupancy_blocks.hpp"
#include "armap/stable_map/voxel_index.hpp"

namespace armap::stable_map {

enum class Policy { kStitch, kLoam, kStable };
enum class CountUnit { kPoints, kScans };  // N of eq. 10: points (the paper) or distinct scans

struct FusionParams {
  Policy policy = Policy::kStable;
  double voxel_m = 0.05;           // eq. 8-10 grid (the paper's 5 cm)
  double stitch_grid_m = 0.0;      // kStitch: 0 keeps every point, > 0 the first point of each cell
  CountUnit count_unit = CountUnit::kScans;
  std::uint32_t tau = 2;           // kStable: a voxel is output when N > tau
  bool free_space = true;          // kStable: rays through a voxel are evidence against it
  double free_margin_m = 1.0;      // the last metres of a ray are never evidence (noise, grazing) ...
  double free_margin_per_m = 0.0;  // ... plus this much per metre of the ray (grazing gets worse with range)
  std::uint32_t free_min_scans = 2;  // voxel dropped after this many scans passed through it since its last hit
  double free_radius_m = 0.025;    // a ray is evidence only when it passes this close to the voxel's centroid (0: anywhere in the voxel)
  bool free_inflate = true;        // no evidence against a voxel next to (26-neighbourhood) one the same scan hit
  std::uint32_t ray_every = 3;       // cast one ray per this many points of a scan (the first one rotates with the scan number)
  std::uint32_t ray_scan_every = 1;  // only every this many scans cast rays (the others still hit)
  std::size_t max_voxels = 200'000'000;  // beyond this, points of new voxels are dropped (counted)
  // Spatial partitions, so that several MapFusion instances can fuse the same scans on several
  // threads (kLoam, kStable): instance `partition` of `partitions` owns the voxels whose x slab
  // (partition_slab_voxels wide) is partition modulo partitions, and keeps a one-voxel margin
  // around them so that its inflation test sees the same hits. Every instance walks every ray; its
  // owned voxels meet exactly the events they meet in one instance, so merge_partitions() of the
  // outputs is output() of one instance, voxel for voxel.
  std::uint32_t partitions = 1;
  std::uint32_t partition = 0;
  std::int32_t partition_slab_voxels = 64;  // 3.2 m at 5 cm: short rays cross few boundaries
  // Surface support (kStable; support_radius_voxels 0: off, surface_support.hpp, README "Surface
  // support"): a voxel that tau or fewer scans hit and no rays cleared is still output when it lies
  // on the plane that the voxels around it form and those voxels were hit over at least
  // support_min_span_scans scans. A wall at range is hit by one or two scans per 5 cm voxel but
  // seen again and again as the walk goes on; a person walking by is locally as flat as a wall but
  // fills a neighbourhood for well under a second.
  std::uint32_t support_radius_voxels = 3;  // the cube of neighbours asked: (2 r + 1)^3 voxels (15 cm: the ring spacing at 4-5 m)
  std::uint32_t support_min_voxels = 6;     // neighbours needed for a plane
  double support_max_thickness_m = 0.01;    // their RMS distance to the fitted plane
  double support_max_offset_m = 0.02;       // the voxel's centroid to that plane
  std::uint32_t support_min_span_scans = 10;  // 1 s of 10 Hz sweeps: a person at 1 m/s crosses 0.35 m + 0.5 m in 0.85 s
  double support_level_deg = 15.0;  // a plane this close to level needs no span: people are upright (0: every plane needs it)
  // Nor does a plane more than this above the floor under the walk (walk_floor.hpp): people are
  // at most ~2 m tall (0: off).
  double support_people_height_m = 2.2;
  std::uint32_t support_passes = 3;         // > 1: voxels supported in a pass support others in the next
};

// std::invalid_argument naming the field when a parameter is out of range.
void validate(const FusionParams& params);
const char* policy_name(Policy policy);
const char* count_unit_name(CountUnit unit);

struct MapPoint {
  Eigen::Vector3f p;
  std::uint32_t points = 0;  // points fused into it
  std::uint32_t scans = 0;   // distinct scans that hit it
  Eigen::Vector3f view = Eigen::Vector3f::Zero();  // unit direction to the sensor of its last hit (zero: no origin given)
  std::uint64_t first_seen = 0;  // (scan number << 32) | index of the first point in it: output()'s order
  bool low_count = false;  // tau or fewer scans saw it: output for its surface support (FusionParams::support_radius_voxels)
  std::uint32_t last_scan = 0;  // scan number of its last hit (first_seen >> 32: of its first)
};

// What the surface support did (keep_supported): for summaries and field checks.
struct SupportReport {
  std::size_t candidates = 0;        // low-count voxels asked
  std::size_t kept = 0;              // of them, supported
  std::size_t kept_above_people = 0;  // of those, by the height rule alone
  std::size_t walk_stations = 0;     // stations of the walk (WalkFloor) ...
  std::size_t floor_stations = 0;    // ... under which a floor was found
  double sensor_height_m = 0.0;      // the sensor's median height above that floor (0: none found)
};

// The outputs of the partitions of one fusion (FusionParams::partitions), merged into the order one
// instance would have output them (by first_seen). With surface support, a partition's output also
// holds its low-count voxels (their support may lie in another partition) and the merge keeps the
// supported ones (keep_supported, on the whole map, with the sensor's walk: MapFusion::walk() of
// any partition, as every one sees every sweep).
// `run` (optional) spreads the support's work over the caller's threads (surface_support.hpp);
// `report` (optional) receives what the support did.
using RangeRunner = armap::RangeRunner;
std::vector<MapPoint> merge_partitions(std::span<const std::vector<MapPoint>> outputs, const FusionParams& params,
                                       std::span<const Eigen::Vector3f> walk = {}, const RangeRunner& run = {},
                                       SupportReport* report = nullptr);

struct FusionStats {
  std::size_t scans = 0;
  std::size_t points_in = 0;
  std::size_t points_rejected = 0;  // non-finite or beyond kMaxAbsCoordinateM
  std::size_t points_dropped = 0;   // max_voxels reached
  std::size_t rays_cast = 0;
  std::size_t ray_steps = 0;    // voxels a ray visited inside blocks that hold voxels
  std::size_t block_skips = 0;  // empty 8^3 blocks a ray jumped over
};

class MapFusion {
 public:
  explicit MapFusion(const FusionParams& params);  // std::invalid_argument on bad params

  // One scan, map frame. `origins` holds the ray origin of each point (size points.size()), one
  // origin for the whole scan (size 1), or nothing (no free-space evidence from this scan). A
  // non-finite origin casts no ray; a non-finite or huge point is ignored.
  void add_scan(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> origins = {});

  // The map: every point (kStitch), every voxel (kLoam), the voxels that pass (kStable); in the
  // order the voxels were first seen. With surface support and partitions > 1: also the low-count
  // voxels, for merge_partitions to decide.
  std::vector<MapPoint> output() const;
  // Whether the output holds the voxel (cell for kStitch with a grid) that contains p: the
  // evaluation's "kept". kStitch without a grid keeps everything. With surface support it asks a
  // cache of output()'s supported voxels (one instance, partitions == 1), built on the first call
  // after add_scan: not for concurrent calls.
  bool keeps(const Eigen::Vector3f& p) const;

  // The voxel (kLoam, kStable) that contains p and its counts, whether output or not; nullopt when
  // no point fell in it (or for kStitch). For diagnostics: why a point was not kept.
  std::optional<MapPoint> voxel_at(const Eigen::Vector3f& p) const;

  // The sensor's position at each sweep that gave origins (their mean), in order: where the
  // operator walked, for the surface support's floor (walk_floor.hpp).
  std::span<const Eigen::Vector3f> walk() const { return walk_; }
  // What output()'s surface support did (one instance; partitions: merge_partitions' report).
  const SupportReport& support_report() const { return support_report_; }

  const FusionParams& params() const { return params_; }
  const FusionStats& stats() const { return stats_; }
  std::size_t voxels() const { return voxels_.size(); }
  // Heap bytes held (voxels, index, stitched points).
  std::size_t bytes() const;

 private:
  struct Voxel {
    Eigen::Vector3f c;                 // centroid (eq. 9) or LOAM point (eq. 8)
    std::uint32_t points = 0;          // N in points
    std::uint32_t scans = 0;           // N in scans
    std::uint32_t last_hit_scan = 0;   // 1-based scan number of the last hit
    std::uint32_t last_free_scan = 0;  // 1-based scan number of the last ray through it
    std::uint32_t last_near_scan = 0;  // 1-based scan number found (lazily) to hit its 26-neighbourhood
    std::uint32_t free_since_hit = 0;  // scans whose rays passed through it since its last hit
    std::uint32_t slot = 0;            // its entry in sums_ while last_hit_scan is this scan
    std::array<std::int8_t, 3> view{};  // direction to the sensor of its last hit, x 127 (for normals' sign)
    bool owned = true;                  // false: a margin voxel of another partition (never output)
    std::uint64_t first_seen = 0;
  };
  struct ScanSum {  // one voxel's points in the scan being added
    std::uint32_t voxel;
    std::uint32_t n;
    Eigen::Vector3d sum;
  };
  bool alive(const Voxel& v) const;   // hit, and not cleared by free space since
  bool counted(const Voxel& v) const; // alive and seen by more than tau (the paper's rule)
  void record_walk(std::span<const Eigen::Vector3f> origins);
  void add_stitch(std::span<const Eigen::Vector3f> points);
  void add_voxels(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> origins);
  void cast_rays(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> origins);
  void cast_ray(const Eigen::Vector3f& o, const Eigen::Vector3f& p);
  bool next_to_a_hit(Voxel& v, const Eigen::Vector3i& cell);
  // 1: this partition's voxel, 0: a margin voxel (next to one), -1: neither (not tracked here).
  int ownership(const Eigen::Vector3i& cell) const;
  int slab_of(int x) const;      // the x slab (partition_slab_voxels wide) of voxel column x
  bool owns_slab(int x) const;   // whether this partition owns that slab

  FusionParams params_;
  float inv_voxel_;
  FusionStats stats_;
  std::uint32_t scan_number_ = 0;
  std::vector<Voxel> voxels_;
  VoxelIndex index_;                                         // kStitch: the voxels that hold a stitched point
  std::vector<Eigen::Vector3f> stitched_;                    // kStitch
  OccupancyBlocks blocks_;                                   // the other policies: which voxels exist, and their index
  std::vector<ScanSum> sums_;                                // per voxel hit by the scan being added
  mutable VoxelIndex supported_;                             // keeps(): low-count voxels output() keeps
  mutable std::uint32_t supported_scan_ = 0;                 // the scan number supported_ was built at (0: never)
  std::vector<Eigen::Vector3f> walk_;                        // walk()
  mutable SupportReport support_report_;                     // support_report()
};

}  // namespace armap::stable_map
