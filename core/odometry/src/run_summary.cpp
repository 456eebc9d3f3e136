#include "armap/odometry/run_summary.hpp"

#include <numbers>

#include <nlohmann/json.hpp>

namespace armap::odometry {

std::string summary_json(const RunInfo& run, const OdometryTally& tally, const std::optional<MapSummary>& map) {
  const Eigen::Vector3d mount_t_mm = run.mount.correction.translation() * 1e3;
  const Eigen::Vector3d mount_rpy_deg = run.mount.correction.rpy() * (180.0 / std::numbers::pi);
  const SweepTiming& tm = run.timing;
  nlohmann::json s;
  s["complete"] = true;
  s["bundle"] = run.input;
  s["sweeps"] = tally.sweeps();
  s["duration_s"] = tally.duration_s();
  s["path_m"] = tally.path_m();
  s["health"] = {{"tracking", tally.health(Health::kTracking)},
                 {"degraded", tally.health(Health::kDegraded)},
                 {"lost", tally.health(Health::kLost)}};
  s["flags"] = {{"degenerate", tally.degenerate()},
                {"no_imu", tally.no_imu()},
                {"jump", tally.jumps()},
                {"map_reset", tally.map_resets()}};
  s["time_ms"] = {{"mean", tm.mean_ms},
                  {"p50", tm.p50_ms},
                  {"p99", tm.p99_ms},
                  {"features", tm.stage_mean_ms[0]},
                  {"deskew", tm.stage_mean_ms[1]},
                  {"registration", tm.stage_mean_ms[2]},
                  {"map_update", tm.stage_mean_ms[3]}};
  s["mount_calibration"] = {{"state", to_string(run.mount.state)},
                            {"translation_mm", {mount_t_mm.x(), mount_t_mm.y(), mount_t_mm.z()}},
                            {"rpy_deg", {mount_rpy_deg.x(), mount_rpy_deg.y(), mount_rpy_deg.z()}},
                            {"decided_after_s", run.mount.elapsed_s},
                            {"kept_sweeps", run.mount.kept_sweeps},
                            {"attempts", run.mount.attempts},
                            {"unobserved_directions", run.mount.unobserved_directions},
                            {"weakest_eigenvalue", run.mount.weakest_eigenvalue}};
  s["options"] = {{"lidar_mask", run.params.lidar_mask},
                  {"imu", run.params.use_imu},
                  {"deskew", run.params.deskew},
                  {"curve_angle", run.params.features.use_curve_angle},
                  {"filters", run.params.features.use_filters}};
  if (map) {
    s["map"] = {{"file", "map.ply"},
                {"voxel_m", map->voxel_m},
                {"coarsened", map->coarsenings},
                {"voxels", map->voxels},
                {"points", map->points},
                {"dropped_points", map->dropped}};
  } else {
    s["map"] = nullptr;
  }
  return s.dump(2) + "\n";
}

}  // namespace armap::odometry
