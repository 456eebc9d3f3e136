// A whole simulated scanning session: the scene, the operator's walk, both lidars, the IMU, the
// time server, the host clock and the captures, written as a capture bundle with ground truth
// (capture-bundle.md). This is what `armap-sim` runs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace armap::sim {

struct ScanSimulationOptions {
  std::string scene = "office";  // a built-in scene name, or a path to a scene file
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  std::string out_dir;
  std::string rig_path;         // the nominal rig file (copied into the manifest)
  double map_spacing_m = 0.02;  // ground_truth/map.ply sampling
  bool write_map = true;
  // Spread of the lidars' true mounting about the rig file's nominal one (per axis, 1 sigma,
  // clamped to 3 sigma); the seed picks the draw, so the same seed with twice the sigma has the
  // same error twice as large.
  double lidar_mount_sigma_m = 0.005;
  double lidar_mount_sigma_deg = 0.15;
  // Faults that make the bundle realistic; tests turn them up or off.
  double imu_garbage_bursts_per_minute = 1.0;
  int imu_corrupt_messages = 1;
  double can_loss_probability = 0.001;
  // Called now and then with the simulated time reached.
  std::function<void(double t_s, double duration_s)> progress;
};

struct ScanSimulationSummary {
  std::string scene;
  std::uint64_t seed = 0;
  double duration_s = 0;
  std::int64_t tst_origin_us = 0;
  std::uint64_t msop_packets[2] = {0, 0};
  std::uint64_t difop_packets[2] = {0, 0};
  std::uint64_t rays_cast = 0;
  std::uint64_t imu_messages = 0, imu_repeats = 0, imu_skips = 0;
  std::uint64_t can_frames_logged = 0, can_frames_lost = 0;
  std::uint64_t captures = 0;
  std::uint64_t gt_poses = 0, gt_map_points = 0;
  std::uint64_t lidar_pcap_bytes = 0, imu_bytes = 0, can_log_bytes = 0, map_bytes = 0;
  double seconds_world_setup = 0, seconds_lidar = 0, seconds_imu_can = 0, seconds_ground_truth = 0;
  double seconds_total = 0;
};

// Throws std::runtime_error with a clear message on bad options, scene or rig.
ScanSimulationSummary run_scan_simulation(const ScanSimulationOptions& options);

// The rig file the tools use when none is named: ARMAP_RIG if set, else the source tree's
// firmware_config/rig.yaml.
std::string default_rig_path();

}  // namespace armap::sim
