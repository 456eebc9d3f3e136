// summary.json, the last file of an odometry run: what the run was given, what its sweeps add up
// to, how long they took, the mount calibration, the map, and "complete": true. Written by
// OdometryOutputWriter::finish; a run that stopped early has none (docs/file-formats.md).
#pragma once

#include <array>
#include <optional>
#include <string>

#include "armap/odometry/decimated_map.hpp"
#include "armap/odometry/lidar_mount_calibration.hpp"
#include "armap/odometry/odometry_params.hpp"
#include "armap/odometry/odometry_tally.hpp"

namespace armap::odometry {

// Wall-clock figures measured by the front end (the odometry itself reads no clock).
struct SweepTiming {
  double mean_ms = 0, p50_ms = 0, p99_ms = 0;
  std::array<double, 4> stage_mean_ms{};  // features, de-skew, registration, map update
};

// What the caller knows about the run that the sweeps do not say.
struct RunInfo {
  std::string input;  // the bundle or pcap, as given
  OdometryParams params;
  MountCalibrationResult mount;
  SweepTiming timing;
};

// The map's figures for the summary (absent when the run wrote no map).
struct MapSummary {
  double voxel_m = 0;    // the final spacing: the requested one doubled per coarsening
  int coarsenings = 0;
  std::size_t voxels = 0;
  std::uint64_t points = 0, dropped = 0;
};

// The JSON text of summary.json (indented, with a final newline).
std::string summary_json(const RunInfo& run, const OdometryTally& tally, const std::optional<MapSummary>& map);

}  // namespace armap::odometry
