// A fused map against the simulator's ground truth (docs/simulator.md): ground_truth/map.ply (the
// static surfaces at 2 cm, people excluded) and ground_truth/dynamic.jsonl (per person a cylinder
// and a 10 Hz track). Each point is static (within d of the static surface), else dynamic (within
// d of a person: at the point's own time for the stitched scans, anywhere along the track for a
// fused map, whose points have no time), else noise. Scores follow DynamicMap_Benchmark (SA, DA,
// AA = sqrt(SA DA)) plus the ghost share of the output and the coverage of the walk-visible surface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/stable_map/map_fusion.hpp"
#include "armap/stable_map/voxel_index.hpp"

namespace armap::stable_map {

struct PersonTrack {
  std::string id;
  double radius_m = 0.25;
  double height_m = 1.75;
  std::vector<double> t_s;               // TST seconds, increasing
  std::vector<Eigen::Vector3d> base;     // centre of the cylinder's base, map frame
};

// dynamic.jsonl as armap-sim writes it; std::runtime_error "FILE:LINE: ..." when malformed.
std::vector<PersonTrack> load_person_tracks(const std::string& path);

// Exact "is any point within r of q" over a fixed point set, r <= the cell size.
class PointGrid {
 public:
  PointGrid(std::span<const Eigen::Vector3f> points, double cell_m);
  bool any_within(const Eigen::Vector3f& q, float r) const;
  std::size_t size() const { return points_.size(); }

 private:
  float inv_cell_;
  std::vector<Eigen::Vector3f> points_;  // sorted by cell
  std::vector<std::uint32_t> begin_;     // per cell, into points_ (+ end)
  VoxelIndex index_;                     // cell key -> cell number
};

enum class Label : std::uint8_t { kStatic, kDynamic, kNoise };

class MapLabeler {
 public:
  // d_m: the match distance (README: why 5 cm). std::invalid_argument for d_m outside (0, 0.5].
  MapLabeler(std::span<const Eigen::Vector3f> static_surface, std::vector<PersonTrack> people, double d_m);
  // A raw (stitched) point observed at t_s.
  Label label_at(const Eigen::Vector3f& p, double t_s) const;
  // A fused map point (no time): dynamic when within d of any person's cylinder along its track.
  Label label_swept(const Eigen::Vector3f& p) const;
  bool near_static(const Eigen::Vector3f& p) const { return static_grid_.any_within(p, d_); }
  float d() const { return d_; }

 private:
  struct Segment {
    std::uint32_t person;
    Eigen::Vector2d a, b;
  };
  bool near_person_at(const Eigen::Vector3f& p, double t_s) const;
  float d_;
  PointGrid static_grid_;
  std::vector<PersonTrack> people_;
  std::vector<Segment> segments_;
  VoxelIndex column_index_;                        // 2D cell -> list number
  std::vector<std::vector<std::uint32_t>> columns_;  // segments crossing each 2D cell
  float inv_column_;
};

// What one method did to the stitched points and what its output is made of.
struct MapScore {
  std::size_t stitched_static = 0, stitched_dynamic = 0, stitched_noise = 0;
  std::size_t kept_static = 0, kept_dynamic = 0, kept_noise = 0;
  std::size_t output_points = 0, output_static = 0, output_ghost = 0, output_noise = 0;
  std::size_t visible_surface = 0, covered_surface = 0;  // ground-truth samples
  double sa() const;     // kept_static / stitched_static
  double da() const;     // 1 - kept_dynamic / stitched_dynamic
  double aa() const;     // sqrt(sa da)
  double ghost_share() const;  // output_ghost / output_points
  double coverage() const;     // covered_surface / visible_surface
};

// One stitched point and whether `fusion` kept it.
void tally_stitched(MapScore& score, Label label, bool kept);
// The method's output points, labelled along the tracks.
void tally_output(MapScore& score, const MapLabeler& labeler, std::span<const MapPoint> output);
// Coverage: ground-truth samples within d of `visible` (the stitched map), and of those the ones
// within d of `output`.
void tally_coverage(MapScore& score, std::span<const Eigen::Vector3f> surface, const PointGrid& visible,
                    const PointGrid& output, float d);

}  // namespace armap::stable_map
