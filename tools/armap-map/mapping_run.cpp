#include "mapping_run.hpp"

#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>

#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/scan_spool.hpp"
#include "armap/io/tum.hpp"
#include "armap/mapping/ray_origins.hpp"
#include "armap/mapping/scan_poses.hpp"
#include "armap/tools/bundle_odometry.hpp"
#include "map_summary.hpp"
#include "sweep_queue.hpp"

namespace armap::tools {

namespace {
constexpr const char* kSpoolFile = "sweeps.spool";
// Shares of the progress bar: the odometry is most of a run.
constexpr double kOdometryShare = 0.6, kMapShare = 0.35;
constexpr std::uint64_t kLidarGapSweeps = 10;
constexpr std::size_t kQueuedSweeps = 16;  // ~16 MB of sweeps in flight at most
}  // namespace

MappingRun::MappingRun(MappingOptions options, ProgressReporter& progress)
    : options_(std::move(options)), progress_(progress) {
  stable_map::validate(options_.fusion);
  report_.input = options_.bundle;
}

void MappingRun::add_flag(const std::string& flag) {
  for (const std::string& f : report_.flags) {
    if (f == flag) return;
  }
  report_.flags.push_back(flag);
}

void MappingRun::run() {
  std::filesystem::create_directories(options_.out_dir);
  // A folder that held an earlier run: its products go first, so nothing stale passes for this run's.
  for (const char* name : {"map.ply", "map.pcd", "trajectory.tum", "summary.json", "topview.png", kSpoolFile}) {
    std::filesystem::remove(out(name));
  }
  try {
    odometry_stage();
    if (report_.sweeps == 0) {
      throw std::runtime_error("0 sweeps: no lidar rotation was decoded from " + options_.bundle);
    }
    // The global optimisation moves the submaps; until it has run, the sweeps keep the odometry's poses.
    final_poses_ = mapping::scan_poses_from_submaps(submaps_, [&] {
      std::vector<Pose3d> T;
      for (const submap::Submap& s : submaps_) T.push_back(s.T_map_submap);
      return T;
    }(), odometry_poses_);
    map_stage();
    write_outputs();
  } catch (...) {
    clock_.stop();
    report_.stages = clock_.stages();
    report_.peak_rss_mb = StageClock::peak_rss_mb();
    if (!options_.keep_spool) std::filesystem::remove(out(kSpoolFile));
    throw;
  }
  if (!options_.keep_spool) std::filesystem::remove(out(kSpoolFile));
}

namespace {
struct SweepForSubmaps {
  std::size_t index = 0;
  TstUs stamp_tst_us = 0;
  Pose3d T_map_base;
  Scan deskewed;
};
// The submap thread stopped on an error: the odometry thread stops too, and the error is rethrown.
struct SubmapThreadStopped {};
}  // namespace

// Two threads: this one decodes and runs the odometry (the long pole, ~12-18 ms a sweep); the
// submap thread writes each de-skewed sweep to the spool and merges it into its submap
// (~4-5 ms a sweep), so the two cores of the backpack computer both work.
void MappingRun::odometry_stage() {
  clock_.start("odometry");
  BundleOdometry odometry({options_.bundle, options_.sensors, options_.odometry});
  const config::RigConfig& rig = odometry.input().rig();
  report_.rig_lidars = rig.lidars.size();
  for (const auto& lidar : rig.lidars) lidar_in_base_.push_back(lidar.T_base_lidar.translation());
  io::ScanSpoolWriter spool(out(kSpoolFile));
  SweepQueue<SweepForSubmaps> queue(kQueuedSweeps);
  std::exception_ptr submap_error;
  std::thread submap_thread([&] {
    try {
      submap::SubmapBuilder builder(options_.submaps);
      while (std::optional<SweepForSubmaps> s = queue.pop()) {
        spool.append(s->index, s->deskewed);
        if (auto closed = builder.add_scan(s->index, s->stamp_tst_us, s->T_map_base, s->deskewed)) {
          submaps_.push_back(std::move(*closed));
        }
      }
      if (auto last_submap = builder.finish()) submaps_.push_back(std::move(*last_submap));
      spool.close();
    } catch (...) {
      submap_error = std::current_exception();
      queue.stop();
    }
  });
  bool have_last = false;
  Pose3d last;
  std::uint64_t gap = 0;
  const std::size_t lidars_used = std::min<std::size_t>(
      rig.lidars.size(), static_cast<std::size_t>(std::popcount(odometry.params().lidar_mask)));
  try {
    odometry.run(
        [&](odometry::OdometryResult& r) {
          const std::size_t n = stamps_.size();
          if (n > 0 && r.stamp_tst_us <= stamps_.back()) return;  // never seen: the front end orders sweeps
          stamps_.push_back(r.stamp_tst_us);
          odometry_poses_.push_back(r.T_map_base);
          if (have_last) report_.path_m += (r.T_map_base.translation() - last.translation()).norm();
          last = r.T_map_base;
          have_last = true;
          switch (r.health) {
            case odometry::Health::kTracking: ++report_.tracking; break;
            case odometry::Health::kDegraded: ++report_.degraded; break;
            case odometry::Health::kLost: ++report_.lost; break;
          }
          if (static_cast<std::size_t>(r.lidars) < lidars_used) {
            ++report_.sweeps_missing_a_lidar;
            report_.longest_lidar_gap = std::max(report_.longest_lidar_gap, ++gap);
          } else {
            gap = 0;
          }
          if (!queue.push({n, r.stamp_tst_us, r.T_map_base, std::move(r.deskewed)})) throw SubmapThreadStopped{};
        },
        [&](double fraction) {
          char detail[96];
          std::snprintf(detail, sizeof detail, "%" PRIu64 " lost", report_.lost);
          progress_.update(kOdometryShare * fraction, "odometry", static_cast<double>(stamps_.size()), "sweeps",
                           detail);
        });
  } catch (const SubmapThreadStopped&) {
    // submap_error holds why.
  } catch (...) {
    queue.stop();
    submap_thread.join();
    throw;
  }
  queue.close();
  submap_thread.join();
  if (submap_error) std::rethrow_exception(submap_error);
  report_.spool_bytes = spool.bytes();
  report_.sweeps = stamps_.size();
  report_.submaps = submaps_.size();
  if (stamps_.size() > 1) report_.duration_s = 1e-6 * static_cast<double>(stamps_.back() - stamps_.front());
  if (const std::string w = odometry.input().clock_warning(); !w.empty()) report_.notices.push_back(w);
  for (const std::string& n : odometry.input().input_notices()) report_.notices.push_back(n);
  if (!odometry.params().use_imu || odometry.front_end().counters().imu_in == 0) add_flag("no_imu");
  // A sweep at either end of the walk may hold one lidar only; a second of them is a lidar gone.
  if (report_.longest_lidar_gap >= kLidarGapSweeps) add_flag("lidar_gap");
  if (report_.lost > 0) add_flag("odometry_lost");
  if (!report_.notices.empty()) add_flag("input_notices");
}

void MappingRun::map_stage() {
  clock_.start("map");
  const mapping::RayOrigins rays(stamps_, final_poses_, lidar_in_base_);
  stable_map::MapFusion fusion(options_.fusion);
  io::ScanSpoolReader spool(out(kSpoolFile));
  std::uint64_t index = 0;
  Scan scan;
  std::vector<Eigen::Vector3f> points, origins;
  std::uint64_t fused = 0;
  while (spool.next(index, scan)) {
    rays.to_map(static_cast<std::size_t>(index), scan, points, origins);
    fusion.add_scan(points, origins);
    ++fused;
    if (fused % 20 == 0 || fused == report_.sweeps) {
      progress_.update(kOdometryShare + kMapShare * static_cast<double>(fused) / static_cast<double>(report_.sweeps),
                       "map", static_cast<double>(fused), "sweeps");
    }
  }
  report_.spool_damage = spool.damage();
  if (!report_.spool_damage.empty() || fused != report_.sweeps) {
    throw std::runtime_error(out(kSpoolFile) + ": " + std::to_string(fused) + " of " + std::to_string(report_.sweeps) +
                             " sweeps read back" + (report_.spool_damage.empty() ? "" : ": " + report_.spool_damage));
  }
  map_ = fusion.output();
  report_.fused_points = fusion.stats().points_in;
  report_.rays_cast = fusion.stats().rays_cast;
}

void MappingRun::write_outputs() {
  clock_.start("outputs");
  std::vector<Eigen::Vector3d> path;
  path.reserve(final_poses_.size());
  for (const Pose3d& T : final_poses_) path.push_back(T.translation());
  mapping::MapCloudStats cloud_stats;
  const io::PointCloud cloud = mapping::map_cloud(map_, path, options_.cloud, &cloud_stats);
  report_.map_points = cloud_stats.points;
  report_.map_points_without_normal = cloud_stats.without_normal;
  io::write_ply(out("map.ply"), cloud);
  io::write_pcd(out("map.pcd"), cloud, io::PcdFormat::kBinaryCompressed);
  std::vector<io::TumPose> trajectory;
  trajectory.reserve(final_poses_.size());
  for (std::size_t i = 0; i < final_poses_.size(); ++i) {
    trajectory.push_back({tst_to_seconds(stamps_[i]), final_poses_[i]});
  }
  io::write_tum(out("trajectory.tum"), trajectory);
  report_.outputs = {"map.ply", "map.pcd", "trajectory.tum", "summary.json"};
  progress_.update(1.0, "outputs", 1, "files");
  clock_.stop();
  report_.stages = clock_.stages();
  report_.peak_rss_mb = StageClock::peak_rss_mb();
  write_summary_json(out("summary.json"), report_, /*complete=*/true);
}

}  // namespace armap::tools
