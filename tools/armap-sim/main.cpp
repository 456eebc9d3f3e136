// armap-sim: writes a capture bundle of a synthetic scan, with ground truth.
//   armap-sim --scene NAME --seed N --duration S --out DIR [--rig FILE] [--no-map]
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "../common/cli_args.hpp"
#include "armap/sim/scan_simulation.hpp"

namespace {

constexpr const char* kUsage =
    "usage: armap-sim --scene NAME --seed N --duration S --out DIR [--rig FILE] [--no-map] [--quiet]\n"
    "  --scene     office | campus | outdoor, or a scene file (default office)\n"
    "  --seed      random seed; the same seed gives the same bundle byte for byte (default 1)\n"
    "  --duration  seconds of scanning to simulate (default 60)\n"
    "  --out       folder to write the bundle into (must not hold a bundle already)\n"
    "  --rig       nominal rig file (default firmware_config/rig.yaml)\n"
    "  --no-map    skip ground_truth/map.ply\n"
    "  --map-spacing M  ground-truth map sample spacing in metres (default 0.02)\n"
    "  --mount-sigma-m M, --mount-sigma-deg D  spread of the lidars' true mounting about the\n"
    "              nominal one, per axis (default 0.005 m, 0.15 deg)\n";

void print_summary(const armap::sim::ScanSimulationSummary& s, const std::string& out) {
  const double mib = 1024.0 * 1024.0;
  std::printf("bundle      %s\n", out.c_str());
  std::printf("scene       %s, seed %llu, %.1f s\n", s.scene.c_str(), static_cast<unsigned long long>(s.seed),
              s.duration_s);
  for (int i = 0; i < 2; ++i) {
    std::printf("lidar %d     %llu MSOP + %llu DIFOP packets (%.1f packets/s)\n", i,
                static_cast<unsigned long long>(s.msop_packets[i]), static_cast<unsigned long long>(s.difop_packets[i]),
                static_cast<double>(s.msop_packets[i] + s.difop_packets[i]) / s.duration_s);
  }
  std::printf("imu         %llu MTData2 messages (%llu repeated, %llu skipped samples)\n",
              static_cast<unsigned long long>(s.imu_messages), static_cast<unsigned long long>(s.imu_repeats),
              static_cast<unsigned long long>(s.imu_skips));
  std::printf("can         %llu frames logged, %llu lost on the way\n",
              static_cast<unsigned long long>(s.can_frames_logged), static_cast<unsigned long long>(s.can_frames_lost));
  std::printf("captures    %llu\n", static_cast<unsigned long long>(s.captures));
  std::printf("truth       %llu poses, %llu map points\n", static_cast<unsigned long long>(s.gt_poses),
              static_cast<unsigned long long>(s.gt_map_points));
  std::printf("sizes       lidar.pcap %.1f MiB, imu.xbus %.2f MiB, can.log %.2f MiB, map.ply %.1f MiB\n",
              static_cast<double>(s.lidar_pcap_bytes) / mib, static_cast<double>(s.imu_bytes) / mib,
              static_cast<double>(s.can_log_bytes) / mib, static_cast<double>(s.map_bytes) / mib);
  std::printf("time        %.2f s total: setup %.2f, imu+can %.2f, lidars %.2f (%.1f M rays/s), truth %.2f\n",
              s.seconds_total, s.seconds_world_setup, s.seconds_imu_can, s.seconds_lidar,
              s.seconds_lidar > 0 ? static_cast<double>(s.rays_cast) / s.seconds_lidar * 1e-6 : 0.0,
              s.seconds_ground_truth);
  std::printf("speed       %.1fx real time\n", s.duration_s / s.seconds_total);
}

}  // namespace

int main(int argc, char** argv) {
  armap::tools::CliArgs args(argc, argv, kUsage);
  armap::sim::ScanSimulationOptions opt;
  bool quiet = false;
  try {
    opt.scene = args.value("--scene", "office");
    opt.seed = args.unsigned_value("--seed", 1);
    opt.duration_s = args.double_value("--duration", 60.0);
    opt.out_dir = args.required("--out");
    opt.rig_path = args.value("--rig", "");
    opt.write_map = !args.flag("--no-map");
    opt.map_spacing_m = args.double_value("--map-spacing", 0.02);
    opt.lidar_mount_sigma_m = args.double_value("--mount-sigma-m", opt.lidar_mount_sigma_m);
    opt.lidar_mount_sigma_deg = args.double_value("--mount-sigma-deg", opt.lidar_mount_sigma_deg);
    if (!(opt.lidar_mount_sigma_m >= 0.0 && opt.lidar_mount_sigma_m <= 0.05)) {
      throw std::runtime_error("--mount-sigma-m: expected 0..0.05 m");
    }
    if (!(opt.lidar_mount_sigma_deg >= 0.0 && opt.lidar_mount_sigma_deg <= 2.0)) {
      throw std::runtime_error("--mount-sigma-deg: expected 0..2 deg");
    }
    quiet = args.flag("--quiet");
    args.reject_unknown();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armap-sim: %s\n%s", e.what(), kUsage);
    return 2;
  }
  // Progress only on a terminal: in logs and pipes a carriage-return counter is noise.
  const bool show_progress = !quiet && ::isatty(STDERR_FILENO) == 1;
  if (show_progress) {
    opt.progress = [last = -1](double t, double total) mutable {
      const int pct = static_cast<int>(100.0 * t / total);
      if (pct / 10 != last / 10) {
        std::fprintf(stderr, "\rarmap-sim: %3d %% (%.0f / %.0f s simulated)", pct, t, total);
        last = pct;
      }
    };
  }
  try {
    const auto summary = armap::sim::run_scan_simulation(opt);
    if (show_progress) std::fprintf(stderr, "\n");
    print_summary(summary, opt.out_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\narmap-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
