// armap-odom: lidar-inertial odometry over a capture bundle (or one lidar's bare pcap).
//   armap-odom BUNDLE [--rig FILE] -o DIR [options]
//   armap-odom FILE.pcap [--rig FILE] [--lidar ID] [--msop-port N] [--difop-port N] -o DIR [options]
// Decodes the input through the drivers (IMU stamped from the CAN pulses), runs the odometry
// sweep by sweep and writes DIR/trajectory.tum, DIR/sweeps.jsonl, DIR/scans/*.pcd, DIR/map.ply and
// DIR/summary.json (see core/odometry/include/armap/odometry/odometry_output.hpp).
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <numbers>
#include <string>

#include "armap/config/shipped_files.hpp"
#include "armap/odometry/odometry_output.hpp"
#include "armap/tools/bundle_odometry.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/progress.hpp"
#include "armap/tools/tool_cli.hpp"

namespace {

namespace odo = armap::odometry;
namespace tools = armap::tools;
using tools::ExitCode;

struct Options {
  std::string bundle, out_dir;
  std::uint16_t msop_port = 0, difop_port = 0;  // 0: the rig's
  armap::bundle_input::SensorInputOptions input;
  odo::OdometryParams params;
  odo::OutputOptions output;
  bool quiet = false;
};

// "all", "horizontal" (lidars[0]) or a non-zero bit mask in decimal ("3": both).
std::uint32_t parse_lidar_mask(const std::string& text) {
  if (text == "all") return 0xFFFFFFFFu;
  if (text == "horizontal") return 1u;
  try {
    return static_cast<std::uint32_t>(tools::parse_uint(text, {1, 0xFFFFFFFFu, "a non-zero 32-bit mask"}));
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--lidars", "expected all, horizontal or a bit mask: " + std::string(e.what()));
  }
}

// Declares the options into o (o's fields hold the defaults --help shows).
void declare_options(CLI::App& app, Options& o) {
  app.add_option("BUNDLE_OR_PCAP", o.bundle,
                 "a capture bundle folder (rig from its manifest unless --rig), or a pcap of one lidar (rig from "
                 "--rig, default " + armap::config::default_rig_path() + "; no IMU)")
      ->required();
  app.add_option("--rig", o.input.rig_path, "rig file");
  app.add_option("--lidar", o.input.lidar_id, "pcap: the rig lidar that recorded it (default: the first)");
  const tools::UintRange port_range{1, 65535, "a UDP port"};
  tools::add_uint_option(app, "--msop-port", o.msop_port, "pcap: the MSOP port the unit sent to", port_range)
      ->default_str("the rig's");
  tools::add_uint_option(app, "--difop-port", o.difop_port, "pcap: the DIFOP port", port_range)
      ->default_str("the rig's");
  app.add_option("-o,--out", o.out_dir,
                 "output folder (created): trajectory.tum, sweeps.jsonl, scans/, map.ply, summary.json")
      ->required();
  app.add_option_function<std::string>(
         "--lidars", [&o](const std::string& text) { o.params.lidar_mask = parse_lidar_mask(text); },
         "all | horizontal (lidars[0] only) | a bit mask such as 1, 2, 3")
      ->default_str("all");
  app.add_flag("!--no-imu", o.params.use_imu, "ignore the IMU (rotation prior and de-skew from the last sweep's motion)");
  app.add_flag("!--no-deskew", o.params.deskew, "take every point at the sweep's reference time (ablation)");
  app.add_flag("!--no-curve-angle", o.params.features.use_curve_angle,
               "features from c1 only, as in LOAM (ablation of paper eq. 2)");
  app.add_flag("!--no-wall-sides", o.params.registration.match.wall_sides,
               "match map points seen from either side of a wall (ablation: a thin wall's faces merge)");
  app.add_flag("!--no-filters", o.params.features.use_filters,
               "no outlier / depth-discontinuity / occlusion filters (ablation of eq. 4)");
  app.add_flag("!--no-mount-calibration", o.params.mount_calibration.enabled,
               "keep the rig file's nominal lidar mounts (no calibration of the tilted lidar in the first seconds)");
  app.add_flag("!--no-scans", o.output.write_scans, "do not write scans/");
  tools::add_uint_option(app, "--scan-every", o.output.scan_every, "keep every N-th de-skewed scan",
                         {1, 1000000, "1 keeps them all"});
  app.add_flag("!--no-map", o.output.write_map, "do not write map.ply");
  tools::add_real_option(app, "--map-voxel", o.output.map.voxel_m, "map.ply voxel spacing, m",
                         {0.01, 10.0, false, false, "a voxel of a map a person can look at"});
  app.add_flag("--allow-nominal-angles", o.input.allow_nominal_angles,
               "decode before the first DIFOP with the rig's nominal angles (warned)");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
}

ExitCode run(Options o) {
  if (o.msop_port != 0) o.input.msop_port = o.msop_port;
  if (o.difop_port != 0) o.input.difop_port = o.difop_port;
  tools::BundleOdometry odometry({o.bundle, o.input, o.params});
  const armap::bundle_input::SensorInput& reader = odometry.input();
  odo::OdometryFrontEnd& front = odometry.front_end();
  odo::OdometryOutputWriter writer(o.out_dir, o.output);
  const odo::OdometryTally& tally = writer.tally();
  const auto started = std::chrono::steady_clock::now();
  tools::ProgressReporter progress("armap-odom", o.quiet);
  odometry.run([&](odo::OdometryResult& result) { writer.write(result); },
               [&](double fraction) {
                 char health[96];
                 std::snprintf(health, sizeof health, "%" PRIu64 " tracking, %" PRIu64 " degraded, %" PRIu64 " lost",
                               tally.health(odo::Health::kTracking), tally.health(odo::Health::kDegraded),
                               tally.health(odo::Health::kLost));
                 progress.update(fraction, "odometry", static_cast<double>(tally.sweeps()), "sweeps", health);
               });
  progress.finish();
  const armap::tools::StageTimer& timer = odometry.timer();
  o.params = odometry.params();

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const auto& ms = timer.sweep_ms();
  double total_ms = 0;
  for (double v : ms) total_ms += v;
  const double n = ms.empty() ? 1.0 : static_cast<double>(ms.size());
  const auto& stage = timer.stage_total_ms();
  const auto& fc = front.counters();
  const auto& imu = front.odometry().imu_counters();

  std::printf("input       %s\n", o.bundle.c_str());
  if (const std::string warning = reader.clock_warning(); !warning.empty()) {
    std::printf("warning     %s\n", warning.c_str());
  }
  for (const std::string& notice : reader.input_notices()) std::printf("warning     %s\n", notice.c_str());
  std::printf("sweeps      %" PRIu64 " over %.1f s of data, path %.1f m\n", tally.sweeps(), tally.duration_s(),
              tally.path_m());
  std::printf("health      tracking %" PRIu64 ", degraded %" PRIu64 ", lost %" PRIu64 "  (degenerate %" PRIu64
              ", no IMU %" PRIu64 ", jumps %" PRIu64 ", map resets %" PRIu64 ")\n",
              tally.health(odo::Health::kTracking), tally.health(odo::Health::kDegraded),
              tally.health(odo::Health::kLost), tally.degenerate(), tally.no_imu(), tally.jumps(), tally.map_resets());
  std::printf(
      "time/sweep  mean %.2f ms, p50 %.2f ms, p99 %.2f ms  (features %.2f, de-skew %.2f, "
      "registration %.2f, map %.2f ms mean)\n",
      total_ms / n, armap::tools::StageTimer::percentile(ms, 50), armap::tools::StageTimer::percentile(ms, 99),
      stage[0] / n, stage[1] / n, stage[2] / n, stage[3] / n);
  std::printf("read        %" PRIu64 " rotations (%" PRIu64 " masked), %" PRIu64 " IMU samples (%" PRIu64
              " refused), %.1f s wall\n",
              fc.scans_in, fc.scans_masked, fc.imu_in, imu.out_of_order + imu.non_finite, wall_s);

  const auto& mount = front.odometry().mount_calibration();
  const Eigen::Vector3d mount_t_mm = mount.correction.translation() * 1e3;
  const Eigen::Vector3d mount_rpy_deg = mount.correction.rpy() * (180.0 / std::numbers::pi);
  std::printf("mounts      %s", odo::to_string(mount.state));
  if (mount.state == odo::MountCalibrationState::kCalibrated) {
    std::printf(": other lidar corrected by %.1f %.1f %.1f mm, roll %.3f pitch %.3f yaw %.3f deg", mount_t_mm.x(),
                mount_t_mm.y(), mount_t_mm.z(), mount_rpy_deg.x(), mount_rpy_deg.y(), mount_rpy_deg.z());
  }
  std::printf(" (after %.1f s, %d sweeps kept, %d attempts, %d directions unobserved)\n", mount.elapsed_s,
              mount.kept_sweeps, mount.attempts, mount.unobserved_directions);

  if (const auto map = writer.map_summary()) {
    std::printf("map         map.ply: %zu voxels of %.2f m%s from %" PRIu64 " points (%" PRIu64 " beyond the grid)\n",
                map->voxels, map->voxel_m, map->coarsenings > 0 ? " (coarsened at the voxel limit)" : "", map->points,
                map->dropped);
  }
  odo::RunInfo info{o.bundle, o.params, mount, {}};
  info.timing = {total_ms / n, armap::tools::StageTimer::percentile(ms, 50),
                 armap::tools::StageTimer::percentile(ms, 99), {stage[0] / n, stage[1] / n, stage[2] / n, stage[3] / n}};
  writer.finish(info);
  if (tally.sweeps() == 0) {
    tools::print_error("armap-odom", "0 sweeps: no lidar rotation was decoded from " + o.bundle + " (" +
                                         std::to_string(fc.scans_in) + " rotations)");
    return ExitCode::kFailure;
  }
  return ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-odom",
                     "Lidar-inertial odometry over a capture bundle (or one lidar's pcap): trajectory.tum, "
                     "sweeps.jsonl, scans/*.pcd, map.ply, summary.json (docs/odometry.md).");
  Options o;
  declare_options(cli.app(), o);
  return cli.run(argc, argv, [&] { return run(o); });
}
