// A whole simulated scanning session: the scene, the operator's walk, both lidars, the IMU, the
// time server, the host clock and the captures, written as a capture bundle with ground truth
// (capture-bundle.md). This is what `armap-sim` runs.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

#include "armap/types/range_runner.hpp"

namespace armap::sim {

constexpr double kMaxScanDurationS = 3600.0;  // one hour of scanning: ~3.6 GB of lidar.pcap
// The ground-truth map holds about (surface area / spacing^2) samples, 24 bytes each in memory and
// in map.ply; this many at most (2.4 GB), so a tiny spacing is refused instead of never ending.
constexpr double kMaxMapSamples = 1e8;
// The lens images' default size, a fraction of the rig's (docs/simulator.md "Lens images": why).
constexpr double kDefaultImageScale = 0.5;

// Where a run is, for a progress display (the simulator prints nothing itself).
struct ScanProgress {
  const char* stage = "";     // "world", "imu+can", "lidars", "camera", "ground truth", "map"
  double amount = 0;          // done in this stage, in `unit`
  const char* unit = "";      // "sim-s" (simulated seconds), "images" or "samples"
  double run_fraction = 0;    // estimated share of the whole run done, 0..1 (stage costs: docs/simulator.md)
};

// An option the simulation cannot run with (a value out of range for this scene, an unknown scene
// name): the caller's usage error, not a failure of the run. option() names the field of
// ScanSimulationOptions ("scene", "duration_s", "map_spacing_m", "image_scale").
class ScanOptionError : public std::invalid_argument {
 public:
  ScanOptionError(std::string option, const std::string& message)
      : std::invalid_argument(message), option_(std::move(option)) {}
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

struct ScanSimulationOptions {
  std::string scene = "office";  // a built-in scene name, or a path to a scene file
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  std::string out_dir;
  std::string rig_path;         // the nominal rig file (copied into the manifest); empty: config::default_rig_path()
  double map_spacing_m = 0.02;  // ground_truth/map.ply sampling
  bool write_map = true;
  // The lens images of every capture (camera/<id>/lens<k>.jpg, ground_truth/depth/,
  // ground_truth/lens_poses.json; docs/simulator.md "Lens images"), at this fraction of the rig's
  // lens size (0 < scale <= 1: width, height, fx, fy, cx, cy scaled). Without them the captures
  // are written as no_images.
  bool write_images = true;
  double image_scale = kDefaultImageScale;
  // Where the lens images' tile rows run (empty: on the simulation's thread); the images are the
  // same either way.
  RangeRunner camera_runner;
  // Spread of the lidars' true mounting about the rig file's nominal one (per axis, 1 sigma,
  // clamped to 3 sigma); the seed picks the draw, so the same seed with twice the sigma has the
  // same error twice as large.
  double lidar_mount_sigma_m = 0.005;
  double lidar_mount_sigma_deg = 0.15;
  // Faults that make the bundle realistic; tests turn them up or off.
  double imu_garbage_bursts_per_minute = 1.0;
  int imu_corrupt_messages = 1;
  double can_loss_probability = 0.001;
  // Called after each stage and within the long ones (each simulated second, each map chunk).
  std::function<void(const ScanProgress&)> progress;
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
  std::uint64_t images = 0;                          // lens images written (as many depth maps)
  std::uint64_t image_bytes = 0, depth_bytes = 0;    // their JPEG and depth PNG bytes
  std::uint64_t gt_poses = 0, gt_map_points = 0;
  std::uint64_t gt_visible_points = 0;  // ground_truth/visible_map.ply: the map samples the walk's returns hit
  std::uint64_t lidar_pcap_bytes = 0, imu_bytes = 0, can_log_bytes = 0, map_bytes = 0;
  double seconds_world_setup = 0, seconds_lidar = 0, seconds_imu_can = 0, seconds_camera = 0, seconds_ground_truth = 0;
  double seconds_total = 0;
};

// Throws ScanOptionError for an option out of range, std::runtime_error with a clear message for a
// bad scene or rig file or a write that failed.
ScanSimulationSummary run_scan_simulation(const ScanSimulationOptions& options);

}  // namespace armap::sim
