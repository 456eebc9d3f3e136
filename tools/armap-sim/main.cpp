// armap-sim: writes a capture bundle of a synthetic scan, with ground truth.
//   armap-sim --scene NAME --seed N --duration S --out DIR [--rig FILE] [--no-map] [--map-spacing M]
//             [--no-images] [--image-scale S] [--threads N] [--json] [--quiet]
#include <cstdio>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/config/shipped_files.hpp"
#include "armap/sim/scan/scan_simulation.hpp"
#include "armap/tools/json_output.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/progress.hpp"
#include "armap/tools/tool_cli.hpp"
#include "row_threads.hpp"

namespace {

namespace tools = armap::tools;
using armap::sim::ScanSimulationSummary;

void print_summary(const ScanSimulationSummary& s, const std::string& out) {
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
  std::printf("captures    %llu, %llu lens images (JPEG %.1f MiB, depth PNG %.1f MiB)\n",
              static_cast<unsigned long long>(s.captures), static_cast<unsigned long long>(s.images),
              static_cast<double>(s.image_bytes) / mib, static_cast<double>(s.depth_bytes) / mib);
  std::printf("truth       %llu poses, %llu map points (%llu seen by the walk)\n",
              static_cast<unsigned long long>(s.gt_poses), static_cast<unsigned long long>(s.gt_map_points),
              static_cast<unsigned long long>(s.gt_visible_points));
  std::printf("sizes       lidar.pcap %.1f MiB, imu.xbus %.2f MiB, can.log %.2f MiB, map.ply %.1f MiB\n",
              static_cast<double>(s.lidar_pcap_bytes) / mib, static_cast<double>(s.imu_bytes) / mib,
              static_cast<double>(s.can_log_bytes) / mib, static_cast<double>(s.map_bytes) / mib);
  std::printf(
      "time        %.2f s total: setup %.2f, imu+can %.2f, lidars %.2f (%.1f M rays/s), camera %.2f, truth %.2f\n",
      s.seconds_total, s.seconds_world_setup, s.seconds_imu_can, s.seconds_lidar,
      s.seconds_lidar > 0 ? static_cast<double>(s.rays_cast) / s.seconds_lidar * 1e-6 : 0.0, s.seconds_camera,
      s.seconds_ground_truth);
  std::printf("speed       %.1fx real time\n", s.duration_s / s.seconds_total);
}

// The --json document (README, "Tool output as JSON").
nlohmann::json summary_json(const ScanSimulationSummary& s, const std::string& out) {
  nlohmann::json j = tools::json_document("armap-sim");
  j["bundle"] = out;
  j["scene"] = s.scene;
  j["seed"] = s.seed;
  j["duration_s"] = s.duration_s;
  j["tst_origin_us"] = s.tst_origin_us;
  for (int i = 0; i < 2; ++i) j["lidars"].push_back({{"msop_packets", s.msop_packets[i]}, {"difop_packets", s.difop_packets[i]}});
  j["imu"] = {{"messages", s.imu_messages}, {"repeats", s.imu_repeats}, {"skips", s.imu_skips}};
  j["can"] = {{"frames_logged", s.can_frames_logged}, {"frames_lost", s.can_frames_lost}};
  j["captures"] = s.captures;
  j["images"] = {{"lens_images", s.images}, {"jpeg_bytes", s.image_bytes}, {"depth_bytes", s.depth_bytes}};
  j["ground_truth"] = {{"poses", s.gt_poses}, {"map_points", s.gt_map_points}, {"visible_map_points", s.gt_visible_points}};
  j["bytes"] = {{"lidar_pcap", s.lidar_pcap_bytes},
                {"imu_xbus", s.imu_bytes},
                {"can_log", s.can_log_bytes},
                {"map_ply", s.map_bytes}};
  j["rays_cast"] = s.rays_cast;
  j["seconds"] = {{"total", s.seconds_total},
                  {"world_setup", s.seconds_world_setup},
                  {"imu_can", s.seconds_imu_can},
                  {"lidars", s.seconds_lidar},
                  {"camera", s.seconds_camera},
                  {"ground_truth", s.seconds_ground_truth}};
  return j;
}

// The option behind a ScanOptionError's field.
std::string flag_of(const std::string& field) {
  if (field == "duration_s") return "--duration";
  if (field == "map_spacing_m") return "--map-spacing";
  if (field == "image_scale") return "--image-scale";
  return "--" + field;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-sim", "Writes a capture bundle of a synthetic scan, with ground truth (ground_truth/).");
  armap::sim::ScanSimulationOptions opt;
  bool no_map = false, no_images = false, json = false, quiet = false;
  unsigned threads = armap::tools::usable_cpus();
  CLI::App& app = cli.app();
  app.add_option("--scene", opt.scene, "office | campus | outdoor, or the path of a scene file")->capture_default_str();
  tools::add_uint_option(app, "--seed", opt.seed, "random seed; the same seed gives the same bundle byte for byte",
                         {0, std::numeric_limits<std::uint64_t>::max(), "a seed is a 64-bit unsigned integer"});
  tools::add_real_option(app, "--duration", opt.duration_s, "seconds of scanning to simulate",
                         {0.0, armap::sim::kMaxScanDurationS, true, false, "at most an hour of scanning"});
  app.add_option("--out", opt.out_dir, "folder to write the bundle into (must not hold a bundle already)")->required();
  app.add_option("--rig", opt.rig_path, "nominal rig file (default " + armap::config::default_rig_path() + ")");
  app.add_flag("--no-map", no_map, "skip ground_truth/map.ply and visible_map.ply");
  tools::add_real_option(app, "--map-spacing", opt.map_spacing_m,
                         "ground-truth map sample spacing in metres; its lower bound is the scene's (at most 1e8 "
                         "samples: sqrt(surface area / 1e8))",
                         {0.0, 1.0, true, false, "a map coarser than 1 m is no ground truth"});
  tools::add_real_option(app, "--mount-sigma-m", opt.lidar_mount_sigma_m,
                         "spread of the lidars' true mounting about the nominal one, per axis, m",
                         {0.0, 0.05, false, false, "a mounting tolerance, not a rebuilt rig"});
  tools::add_real_option(app, "--mount-sigma-deg", opt.lidar_mount_sigma_deg,
                         "spread of the lidars' true mounting rotation about the nominal one, per axis, deg",
                         {0.0, 2.0, false, false, "a mounting tolerance, not a rebuilt rig"});
  app.add_flag("--no-images", no_images,
               "no lens images: captures are written as no_images, without ground_truth/depth/ and lens_poses.json");
  tools::add_real_option(app, "--image-scale", opt.image_scale,
                         "lens images at this fraction of the rig's lens size (width, height, fx, fy, cx, cy "
                         "scaled; 1 = the rig's 2304 x 3840)",
                         {0.0, 1.0, true, false, "a fraction of the lens's own size"});
  tools::add_uint_option(app, "--threads", threads,
                         "threads rendering the lens images (default: the CPUs this process may use); the bundle "
                         "is the same byte for byte whatever the count",
                         {1, 256, "one thread at least, 256 at most"});
  // The field's small faults the simulator puts in every bundle (a real line and bus have them);
  // tests that inject faults of their own turn them off to see only theirs.
  unsigned corrupt_imu = static_cast<unsigned>(opt.imu_corrupt_messages);
  tools::add_uint_option(app, "--imu-corrupt-messages", corrupt_imu,
                         "IMU messages sent with a bad checksum (line noise), at random pulses",
                         {0, 1000000, "a count of messages"})
      ->capture_default_str();
  tools::add_real_option(app, "--can-loss", opt.can_loss_probability,
                         "probability that a time-server frame is lost on the bus before the host logs it",
                         {0.0, 0.5, false, false, "a probability; half the frames lost is no bus"})
      ->capture_default_str();
  app.add_flag("--json", json, "print the summary as one JSON document on stdout");
  app.add_flag("--quiet", quiet, "no progress on stderr");

  return cli.run(argc, argv, [&] {
    opt.write_map = !no_map;
    opt.write_images = !no_images;
    opt.imu_corrupt_messages = static_cast<int>(corrupt_imu);
    opt.camera_runner = armap::tools::row_threads(threads);
    tools::ProgressReporter progress(cli.tool(), quiet);
    opt.progress = [&progress](const armap::sim::ScanProgress& p) {
      progress.update(p.run_fraction, p.stage, p.amount, p.unit);
    };
    ScanSimulationSummary summary;
    try {
      summary = armap::sim::run_scan_simulation(opt);
    } catch (const armap::sim::ScanOptionError& e) {
      throw tools::UsageError(flag_of(e.option()) + ": " + e.what());
    }
    progress.finish();
    if (json) {
      tools::print_json(summary_json(summary, opt.out_dir));
    } else {
      print_summary(summary, opt.out_dir);
    }
    return tools::ExitCode::kOk;
  });
}
