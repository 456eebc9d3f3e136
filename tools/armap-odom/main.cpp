// armap-odom: lidar-inertial odometry over a capture bundle (or one lidar's bare pcap).
//   armap-odom BUNDLE [--rig FILE] -o DIR [options]
//   armap-odom FILE.pcap [--rig FILE] [--lidar ID] [--msop-port N] [--difop-port N] -o DIR [options]
// Decodes the input through the drivers (IMU stamped from the CAN pulses), runs the odometry
// sweep by sweep and writes DIR/trajectory.tum, DIR/sweeps.jsonl, DIR/scans/*.pcd, DIR/map.ply and
// DIR/summary.json through the odometry's output writer (odometry_output.hpp).
#include <unistd.h>

#include <array>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "../common/cli_args.hpp"
#include "armap/drivers/bundle_input/sensor_input.hpp"
#include "armap/odometry/odometry_front_end.hpp"
#include "armap/odometry/odometry_output.hpp"
#include "stage_timer.hpp"

namespace {

namespace odo = armap::odometry;

constexpr const char* kUsage =
    "usage: armap-odom BUNDLE_OR_PCAP [--rig FILE] -o DIR [options]\n"
    "  BUNDLE_OR_PCAP     a capture bundle folder (rig from its manifest unless --rig), or a pcap of\n"
    "                     one lidar (rig from --rig, default firmware_config/rig.yaml; no IMU)\n"
    "  --lidar ID         pcap: the rig lidar that recorded it (default: the first)\n"
    "  --msop-port N      pcap: the MSOP port the unit sent to (default: the rig's)\n"
    "  --difop-port N     pcap: the DIFOP port (default: the rig's)\n"
    "  -o DIR             output folder (created): trajectory.tum, sweeps.jsonl, scans/, map.ply, summary.json\n"
    "  --lidars L         all (default) | horizontal (lidars[0] only) | a bit mask such as 1, 2, 3\n"
    "  --no-imu           ignore the IMU (rotation prior and de-skew from the last sweep's motion)\n"
    "  --no-deskew        take every point at the sweep's reference time (ablation)\n"
    "  --no-curve-angle   features from c1 only, as in LOAM (ablation of paper eq. 2)\n"
    "  --no-filters       no outlier / depth-discontinuity / occlusion filters (ablation of eq. 4)\n"
    "  --no-mount-calibration  keep the rig file's nominal lidar mounts (no calibration in the first seconds)\n"
    "  --no-scans         do not write scans/\n"
    "  --scan-every N     keep every N-th de-skewed scan (default 1)\n"
    "  --no-map           do not write map.ply\n"
    "  --map-voxel M      map.ply voxel spacing in metres (default 0.1)\n"
    "  --allow-nominal-angles  decode before the first DIFOP with the rig's nominal angles (warned)\n"
    "  --quiet            no progress line\n"
    "Exit status: 0 done, 1 bad arguments, unreadable input or a failed write (disk full), 2 no sweep\n"
    "could be formed. Until a run completes its trajectory is DIR/trajectory.tum.partial.\n";

struct Options {
  std::string bundle, out_dir;
  armap::bundle_input::SensorInputOptions input;
  odo::OdometryParams params;
  odo::OutputOptions output;
  bool quiet = false;
};

std::uint32_t parse_lidar_mask(const std::string& text) {
  if (text == "all") return 0xFFFFFFFFu;
  if (text == "horizontal") return 1u;
  char* end = nullptr;
  const unsigned long v = std::strtoul(text.c_str(), &end, 0);
  if (end == text.c_str() || *end != '\0' || v == 0) {
    throw std::runtime_error("--lidars: expected all, horizontal or a non-zero bit mask, got '" + text + "'");
  }
  return static_cast<std::uint32_t>(v);
}

Options parse(int argc, char** argv) {
  armap::tools::CliArgs args(argc, argv, kUsage);
  Options o;
  o.out_dir = args.required("-o");
  o.input.rig_path = args.value("--rig", "");
  o.input.lidar_id = args.value("--lidar", "");
  auto port = [&args](const char* name) {
    const auto v = args.unsigned_value(name, 0);
    if (v > 65535) throw std::runtime_error(std::string(name) + ": expected a UDP port (1..65535)");
    return v == 0 ? -1 : static_cast<int>(v);
  };
  o.input.msop_port = port("--msop-port");
  o.input.difop_port = port("--difop-port");
  o.params.lidar_mask = parse_lidar_mask(args.value("--lidars", "all"));
  o.params.use_imu = !args.flag("--no-imu");
  o.params.deskew = !args.flag("--no-deskew");
  o.params.features.use_curve_angle = !args.flag("--no-curve-angle");
  o.params.features.use_filters = !args.flag("--no-filters");
  o.params.mount_calibration.enabled = !args.flag("--no-mount-calibration");
  o.output.write_scans = !args.flag("--no-scans");
  o.output.scan_every = static_cast<std::uint32_t>(args.unsigned_value("--scan-every", 1));
  o.output.write_map = !args.flag("--no-map");
  o.output.map.voxel_m = args.double_value("--map-voxel", o.output.map.voxel_m);
  o.input.allow_nominal_angles = args.flag("--allow-nominal-angles");
  o.quiet = args.flag("--quiet");
  const auto pos = args.positional();
  args.reject_unknown();
  if (pos.size() != 1) throw std::runtime_error("expected exactly one BUNDLE folder or pcap file");
  o.bundle = pos[0];
  return o;
}

int run(Options o) {
  armap::bundle_input::SensorInput reader(o.bundle, o.input);
  if (reader.is_pcap()) {
    // One lidar, no IMU: the odometry runs on that lidar's rotations alone.
    o.params.use_imu = false;
    o.params.lidar_mask = 1u << reader.pcap_lidar_index();
  }
  odo::OdometryFrontEnd front(reader.rig(), o.params);
  odo::OdometryOutputWriter writer(o.out_dir, o.output);
  armap::tools::StageTimer timer;
  front.odometry().set_observer(&timer);
  const odo::OdometryTally& tally = writer.tally();
  odo::OdometryResult result;
  auto last_progress = std::chrono::steady_clock::now();
  const auto started = last_progress;
  const bool to_terminal = ::isatty(STDERR_FILENO) != 0;

  auto drain = [&] {
    for (;;) {
      timer.begin_sweep();
      if (!front.poll(result)) break;
      timer.end_sweep();
      writer.write(result);
    }
  };

  armap::bundle_input::SensorEvent event;
  while (reader.next(event)) {
    using Kind = armap::bundle_input::SensorEvent::Kind;
    if (event.kind == Kind::kScan) {
      front.add_scan(std::move(event.scan));
    } else if (event.kind == Kind::kImu) {
      front.add_imu(event.imu);
    }
    drain();
    // On a terminal the progress line is rewritten every second; into a log, a line every 10 s.
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && now - last_progress > (to_terminal ? std::chrono::seconds(1) : std::chrono::seconds(10))) {
      std::fprintf(stderr,
                   "%s%5.1f %%  %" PRIu64 " sweeps  %" PRIu64 " tracking  %" PRIu64 " degraded  %" PRIu64 " lost%s",
                   to_terminal ? "\r" : "", 100.0 * reader.progress(), tally.sweeps(), tally.health(odo::Health::kTracking),
                   tally.health(odo::Health::kDegraded), tally.health(odo::Health::kLost), to_terminal ? "   " : "\n");
      last_progress = now;
    }
  }
  front.finish();
  drain();
  if (!o.quiet && to_terminal) std::fputc('\n', stderr);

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
  const Eigen::Vector3d mount_rpy_deg = mount.correction.rpy() * (180.0 / M_PI);
  std::printf("mounts      %s", odo::to_string(mount.state));
  if (mount.state == odo::MountCalibrationState::kCalibrated) {
    std::printf(": other lidar corrected by %.1f %.1f %.1f mm, roll %.3f pitch %.3f yaw %.3f deg", mount_t_mm.x(),
                mount_t_mm.y(), mount_t_mm.z(), mount_rpy_deg.x(), mount_rpy_deg.y(), mount_rpy_deg.z());
  }
  std::printf(" (after %.1f s, %d sweeps kept, %d attempts, %d directions unobserved)", mount.elapsed_s,
              mount.kept_sweeps, mount.attempts, mount.unobserved_directions);
  std::printf("\n");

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
    std::fprintf(stderr, "armap-odom: 0 sweeps: no lidar rotation was decoded from %s (%" PRIu64 " rotations)\n",
                 o.bundle.c_str(), fc.scans_in);
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armap-odom: %s\n", e.what());
    return 1;
  }
}
