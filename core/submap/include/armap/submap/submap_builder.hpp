// Cuts the odometry's sweeps into submaps as they come: a submap closes when the walk has gone
// max_length_m or turned max_turn_rad since its first sweep, when it spans max_duration_s (standing
// still), or at max_scans. Its points are merged on a voxel grid as they arrive
// (odometry::DecimatedMap: one mean per voxel, one grid per lidar) in the frame of the submap's first sweep and moved
// into the middle sweep's frame when it closes, so no sweep is held whole: memory is one voxel grid
// being filled plus the closed submaps' voxels.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "armap/odometry/decimated_map.hpp"
#include "armap/submap/submap.hpp"
#include "armap/types/scan.hpp"

namespace armap::submap {

struct SubmapParams {
  double max_length_m = 3.0;     // walked; at 1 m/s three seconds, small enough to keep odometry drift in it at mm
  double max_turn_rad = 1.57;    // a corner closes it: the two arms are registered as two submaps
  double max_duration_s = 5.0;   // standing still
  std::size_t max_scans = 60;
  double voxel_m = 0.1;          // one point per 10 cm voxel: ~20k points for 3 m of a room (the GICP bench's size)
};

class SubmapBuilder {
 public:
  // std::invalid_argument for non-positive limits or a voxel outside DecimatedMap's range.
  explicit SubmapBuilder(const SubmapParams& params = {});

  // One sweep: its number in the input, stamp, pose (T_map_base) and de-skewed points in base.
  // Returns the submap it closed, if it closed one (the sweep then starts the next submap).
  std::optional<Submap> add_scan(std::size_t scan_index, TstUs stamp_tst_us, const Pose3d& T_map_base,
                                 const Scan& deskewed_base);
  // The walk ended: the open submap, if it has a sweep.
  std::optional<Submap> finish();

 private:
  bool full(TstUs stamp_tst_us, const Pose3d& T_map_base) const;
  Submap close();

  SubmapParams params_;
  odometry::DecimatedMapParams grid_params_;  // one grid per submap, at params_.voxel_m
  std::size_t next_index_ = 0;
  double walked_m_ = 0;
  bool have_last_ = false;
  Pose3d last_pose_;
  // The open submap.
  std::vector<std::size_t> scans_;
  std::vector<TstUs> stamps_;
  std::vector<Pose3d> T_map_scan_;
  std::vector<double> path_at_scan_;
  // One grid per lidar_id, in the first sweep's frame. Each point enters with its sweep's position
  // in the submap as its intensity, so the grid's mean intensity is the mean position (point_scan).
  std::map<std::uint8_t, std::unique_ptr<odometry::DecimatedMap>> grids_;
  Scan split_;  // scratch: one lidar's points of the sweep being added
};

}  // namespace armap::submap
