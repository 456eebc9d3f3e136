#include "armap/sim/scan/scan_simulation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_writer.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/io/durable_file.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/io/xbus_stream.hpp"
#include "armap/sim/sensors/host_clock_model.hpp"
#include "armap/sim/sensors/mti3_simulator.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/common/random.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/sensors/rs16_simulator.hpp"
#include "armap/sim/world/scene.hpp"
#include "armap/sim/scan/session_imu.hpp"
#include "armap/sim/world/surface_sampler.hpp"
#include "armap/sim/sensors/time_server_simulator.hpp"
#include "armap/sim/camera/scene_shader.hpp"
#include "capture_camera.hpp"
#include "hit_voxels.hpp"
#include "true_rig.hpp"

namespace armap::sim {

namespace fs = std::filesystem;

namespace {

constexpr double kGtTrajectoryHz = 200.0;
constexpr double kDynamicTrackHz = 10.0;
constexpr const char* kGtSimulation = "ground_truth/simulation.json";
constexpr const char* kGtVisibleMap = "ground_truth/visible_map.ply";
constexpr const char* kGtLensPoses = "ground_truth/lens_poses.json";

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// map frame (rig.md): z up, origin and yaw at the first pose; roll and pitch stay gravity-aligned.
Pose3d map_from_world(const OperatorTrajectory& trajectory) {
  const Pose3d first = trajectory.pose(0.0);
  const double yaw = first.rpy().z();
  return Pose3d::from_xyz_rpy(first.translation(), 0.0, 0.0, yaw).inverse();
}

// The session starts on a fixed day (UTC) at a time that depends on the seed and is not on a
// whole second, so nothing downstream can rely on t = 0 being a PPS edge.
TstUs session_start_tst(std::uint64_t seed) {
  UtcDateTime start{2026, 5, 12, 9, 30, 0, 0};
  return tst_from_utc(start) + static_cast<TstUs>(seed % 997) * 3'600'000 + 370'123;
}

// A built-in scene by name, or a scene file by path; an unknown name lists the built-in ones.
std::string resolve_scene(const std::string& scene) {
  if (scene.find('/') != std::string::npos || scene.ends_with(".yaml")) return scene;
  const std::string path = scene_path(scene);
  if (fs::exists(path)) return path;
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(default_scene_dir(), ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ScanOptionError("scene", "unknown scene '" + scene + "' (built-in: " + list + " in " + default_scene_dir() +
                                    "; or give the path of a scene file)");
}

std::array<std::uint8_t, 4> ip_or_throw(const std::string& text, const std::string& what) {
  std::array<std::uint8_t, 4> ip{};
  if (!io::parse_ipv4(text, ip)) throw std::runtime_error(what + ": not an IPv4 address: " + text);
  return ip;
}

Rs16SimConfig lidar_config(const config::RigConfig& nominal, const config::RigConfig& truth, std::size_t index,
                           Random& rng) {
  const auto& nom = nominal.lidars[index];
  Rs16SimConfig c;
  c.lidar_index = static_cast<std::uint8_t>(index);
  c.T_base_lidar_true = truth.lidars[index].T_base_lidar;
  for (int k = 0; k < 16; ++k) {
    // Per-unit calibration differs from nominal by a few hundredths of a degree (sensors.md §1.4).
    const double nominal_deg = nom.nominal_vertical_angles_rad[static_cast<std::size_t>(k)] * 180.0 / std::numbers::pi;
    c.vertical_angles_deg[static_cast<std::size_t>(k)] = nominal_deg + 0.03 * std::clamp(rng.normal(), -2.0, 2.0);
  }
  c.rpm = nom.rpm;
  c.azimuth_phase_deg = rng.uniform(0.0, 360.0);
  c.range_min_m = nom.range_min_m;
  c.range_max_m = nom.range_max_m;
  c.temperature_c = rng.uniform(38.0, 52.0);
  c.difop.rpm = static_cast<std::uint16_t>(nom.rpm);
  c.difop.lidar_ip = ip_or_throw(nom.lidar_ip, "lidars[" + std::to_string(index) + "].lidar_ip");
  c.difop.host_ip = ip_or_throw(nom.host_ip, "lidars[" + std::to_string(index) + "].host_ip");
  c.difop.mac = {0x40, 0x2c, 0x76, 0x10, static_cast<std::uint8_t>(rng.below(256)), static_cast<std::uint8_t>(index)};
  c.difop.msop_port = nom.msop_port;
  c.difop.difop_port = nom.difop_port;
  for (auto& b : c.difop.serial_number) b = static_cast<std::uint8_t>(rng.below(256));
  c.difop.return_mode = nom.return_mode == config::ReturnMode::kDual   ? 0x00
                        : nom.return_mode == config::ReturnMode::kLast ? 0x02
                                                                       : 0x01;
  c.difop.real_time_rpm = nom.rpm;
  c.difop.vertical_angles_deg = c.vertical_angles_deg;
  return c;
}

io::CanLogRecord to_log_record(const CanWireFrame& f, HostNs host_ns, const std::string& interface) {
  io::CanLogRecord r;
  r.host_ns = host_ns;
  r.interface = interface;
  r.can_id = f.id;
  r.extended = false;
  r.rtr = false;
  r.dlc = f.dlc;
  r.data = f.data;
  return r;
}

void write_dynamic_tracks(const std::string& path, const PeopleModel& people, const Pose3d& T_map_world,
                          double duration_s, TstUs tst_origin_us) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot create");
  const double map_yaw = T_map_world.rpy().z();
  for (std::size_t i = 0; i < people.size(); ++i) {
    const PersonSpec& spec = people.spec(i);
    nlohmann::json j;
    j["id"] = spec.id;
    j["kind"] = "person";
    j["shape"] = {{"type", "cylinder"}, {"radius_m", spec.radius_m}, {"height_m", spec.height_m}};
    j["frame"] = "map";
    j["track_fields"] = {"t", "x", "y", "z", "yaw"};  // t: TST seconds; x y z: base of the cylinder
    nlohmann::json track = nlohmann::json::array();
    const auto n = static_cast<long>(std::floor(duration_s * kDynamicTrackHz));
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / kDynamicTrackHz;
      const PersonState s = people.state(i, t);
      const Eigen::Vector3d p = T_map_world * Eigen::Vector3d(s.xy.x(), s.xy.y(), 0.0);
      const double t_tst = tst_to_seconds(tst_origin_us + seconds_to_tst(t));
      track.push_back({t_tst, p.x(), p.y(), p.z(), std::remainder(s.heading_rad + map_yaw, 2 * std::numbers::pi)});
    }
    j["track"] = track;
    out << j.dump() << "\n";
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

// The map's sample count is about area / spacing^2: refuse a spacing that would exceed
// kMaxMapSamples, naming the smallest one this scene allows.
void check_map_spacing(const std::string& scene, double area_m2, double spacing_m) {
  if (!std::isfinite(spacing_m) || !(spacing_m > 0.0)) {
    throw ScanOptionError("map_spacing_m", "map spacing must be a positive number of metres");
  }
  const double samples = area_m2 / (spacing_m * spacing_m);
  if (samples <= kMaxMapSamples) return;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "map spacing %g m is too fine for the %s scene: its %.0f m^2 of surfaces would need about %.2g "
                "samples, more than the %.0e a map may hold; the smallest spacing for this scene is %.4f m",
                spacing_m, scene.c_str(), area_m2, samples, kMaxMapSamples,
                std::ceil(std::sqrt(area_m2 / kMaxMapSamples) * 1e4) * 1e-4);
  throw ScanOptionError("map_spacing_m", buf);
}

// What each stage costs in wall seconds on one core (docs/simulator.md, "Where the time goes"):
// only the ratios matter, for ScanProgress::run_fraction.
constexpr double kSetupCostS = 0.1;
constexpr double kImuCanCostPerSimS = 0.001;
constexpr double kLidarCostPerSimS = 0.3;
constexpr double kTruthCostPerSimS = 0.001;
constexpr double kMapCostPerSample = 4e-7;
constexpr double kImageCostPerPixel = 1.5e-7;  // render + JPEG + depth PNG, one core

enum class Stage : int { kWorld, kImuCan, kLidars, kCamera, kTruth, kMap, kCount };
constexpr const char* kStageNames[] = {"world", "imu+can", "lidars", "camera", "ground truth", "map"};

// Turns "stage k, this far" into the share of the whole run, from the stage costs.
class RunProgress {
 public:
  RunProgress(const ScanSimulationOptions& opt, double map_samples, double image_pixels) : callback_(opt.progress) {
    cost_[0] = kSetupCostS;
    cost_[1] = kImuCanCostPerSimS * opt.duration_s;
    cost_[2] = kLidarCostPerSimS * opt.duration_s;
    cost_[3] = kImageCostPerPixel * image_pixels;
    cost_[4] = kTruthCostPerSimS * opt.duration_s;
    cost_[5] = kMapCostPerSample * map_samples;
    for (double c : cost_) total_ += c;
  }

  void report(Stage stage, double stage_fraction, double amount, const char* unit) const {
    if (!callback_) return;
    const auto k = static_cast<std::size_t>(stage);
    double done = 0.0;
    for (std::size_t i = 0; i < k; ++i) done += cost_[i];
    done += cost_[k] * std::clamp(stage_fraction, 0.0, 1.0);
    callback_({kStageNames[k], amount, unit, total_ > 0.0 ? done / total_ : 1.0});
  }

 private:
  std::function<void(const ScanProgress&)> callback_;
  std::array<double, static_cast<std::size_t>(Stage::kCount)> cost_{};
  double total_ = 0.0;
};

// The operator presses "capture" about a second after coming to a halt, if the stop is long enough
// for the four exposures.
std::vector<CaptureRequest> capture_requests(const OperatorTrajectory& trajectory, double duration_s, TstUs tst0) {
  std::vector<CaptureRequest> requests;
  std::uint32_t next_capture_id = 1;
  for (const StopInterval& stop : trajectory.stops()) {
    const double t_press = stop.t_begin_s + 0.8;
    if (stop.t_end_s - stop.t_begin_s < 1.5 || t_press >= duration_s - 0.1) continue;
    CaptureRequest r;
    r.capture_id = static_cast<std::uint8_t>(next_capture_id++ & 0xFF);
    r.trigger_tst_us = tst0 + seconds_to_tst(t_press);
    r.lens_mask = 0x0F;
    requests.push_back(r);
  }
  return requests;
}

void check_image_scale(const config::RigConfig& rig, double scale) {
  try {
    for (const config::LensConfig& lens : rig.camera.lenses) scaled_lens(lens, scale);
  } catch (const std::invalid_argument& e) {
    throw ScanOptionError("image_scale", e.what());
  }
}

// The pixels the camera stage will render: the stage's share of the progress bar.
double image_pixels(const config::RigConfig& rig, const std::vector<CaptureRequest>& requests, double scale) {
  double per_capture = 0.0;
  for (const config::LensConfig& lens : rig.camera.lenses) per_capture += lens.width * scale * lens.height * scale;
  return per_capture * static_cast<double>(requests.size());
}

struct CameraStage {
  const ScanSimulationOptions& opt;
  const RayCaster& caster;
  const Scene& scene;
  const PeopleModel& people;
  const config::CameraConfig& true_camera;
  const OperatorTrajectory& trajectory;
  TstUs tst0;
  Pose3d T_map_world;
};

// Every capture's lens images at its shutter instant (unless the options skip them), then its line
// in camera/captures.jsonl, written once its files exist (as the recorder does), and
// ground_truth/lens_poses.json.
void write_captures(const CameraStage& c, std::vector<CaptureEvent>& captures, bundle::BundleWriter& writer,
                    const RunProgress& progress, ScanSimulationSummary& sum) {
  if (!c.opt.write_images) {
    for (const CaptureEvent& e : captures) writer.write_capture(e);
    sum.captures = captures.size();
    progress.report(Stage::kCamera, 1.0, 0.0, "images");
    return;
  }
  const SceneShader shader(c.scene, c.people, c.opt.seed);
  CaptureCamera camera(c.caster, shader, c.true_camera, c.opt.image_scale, c.opt.out_dir, c.opt.camera_runner);
  // The light differs a little from one capture to the next (clouds, lamps): +-12 %.
  Random light(c.opt.seed, "camera-exposure");
  for (std::size_t i = 0; i < captures.size(); ++i) {
    CaptureEvent& e = captures[i];
    const double t_s = tst_to_seconds(e.tst_us - c.tst0);  // simulation seconds
    camera.shoot(e, c.trajectory.pose(t_s), t_s, light.uniform(0.88, 1.12), c.T_map_world);
    writer.write_capture(e);
    progress.report(Stage::kCamera, static_cast<double>(i + 1) / static_cast<double>(captures.size()),
                    static_cast<double>(camera.shots().size()), "images");
  }
  progress.report(Stage::kCamera, 1.0, static_cast<double>(camera.shots().size()), "images");
  sum.captures = captures.size();
  sum.images = camera.shots().size();
  sum.image_bytes = camera.jpeg_bytes();
  sum.depth_bytes = camera.depth_bytes();
  const fs::path poses = fs::path(c.opt.out_dir) / kGtLensPoses;
  fs::create_directories(poses.parent_path());
  io::write_file_durably(poses.string(), lens_poses_json(camera.shots(), c.opt.image_scale));
  writer.register_file(kGtLensPoses, camera.shots().size());
}

}  // namespace

ScanSimulationSummary run_scan_simulation(const ScanSimulationOptions& opt) {
  const auto t_start = Clock::now();
  if (opt.out_dir.empty()) throw std::runtime_error("no output folder given");
  if (!(opt.duration_s > 0.0) || opt.duration_s > kMaxScanDurationS) {
    throw ScanOptionError("duration_s", "duration must be in (0, " + std::to_string(kMaxScanDurationS) + "] s, got " +
                                            std::to_string(opt.duration_s));
  }
  ScanSimulationSummary sum;
  sum.seed = opt.seed;
  sum.duration_s = opt.duration_s;

  // --- world -----------------------------------------------------------------------------------
  const std::string rig_path = opt.rig_path.empty() ? config::default_rig_path() : opt.rig_path;
  const std::string rig_text = read_text(rig_path);
  const config::RigConfig rig = config::parse_rig_config(rig_text, rig_path);
  if (rig.lidars.size() != 2) throw std::runtime_error(rig_path + ": the simulator models the two-lidar rig of rig.md");
  const std::string scene_file = resolve_scene(opt.scene);
  const Scene scene = load_scene(scene_file);
  sum.scene = scene.name;
  const double map_area_m2 = opt.write_map ? sampled_surface_area_m2(scene) : 0.0;
  if (opt.write_map) check_map_spacing(scene.name, map_area_m2, opt.map_spacing_m);
  const double expected_map_samples = opt.write_map ? map_area_m2 / (opt.map_spacing_m * opt.map_spacing_m) : 0.0;
  if (opt.write_images) check_image_scale(rig, opt.image_scale);
  const PeopleModel people(scene.people);
  const RayCaster caster(scene, people);
  const OperatorTrajectory trajectory(scene, opt.seed, opt.duration_s);
  Random rig_rng(opt.seed, "mounting");
  MountingError mounting;
  mounting.lidar_translation_sigma_m = opt.lidar_mount_sigma_m;
  mounting.lidar_rotation_sigma_rad = opt.lidar_mount_sigma_deg * std::numbers::pi / 180.0;
  const config::RigConfig truth = perturb_mountings(rig, mounting, rig_rng);
  const TstUs tst0 = session_start_tst(opt.seed);
  const TstUs tst_end = tst0 + seconds_to_tst(opt.duration_s);
  sum.tst_origin_us = tst0;
  const Pose3d T_map_world = map_from_world(trajectory);
  const std::vector<CaptureRequest> requests = capture_requests(trajectory, opt.duration_s, tst0);
  const RunProgress progress(opt, expected_map_samples,
                             opt.write_images ? image_pixels(rig, requests, opt.image_scale) : 0.0);
  sum.seconds_world_setup = seconds_since(t_start);
  progress.report(Stage::kWorld, 1.0, 1.0, "scene");

  bundle::BundleWriterOptions wopt;
  wopt.software_version = std::string("armap-sim ") + ARMAP_VERSION_STRING;
  wopt.rig_yaml = rig_text;
  wopt.rig_source = rig_path;
  wopt.extra["producer"] = "armap-sim";
  wopt.extra["simulation"] = {{"scene", scene.name}, {"seed", opt.seed}, {"duration_s", opt.duration_s}};
  if (opt.write_images) wopt.extra["simulation"]["image_scale"] = opt.image_scale;
  bundle::BundleWriter writer(opt.out_dir, wopt);

  Random host_rng(opt.seed, "host-clock");
  HostClockConfig host_cfg;
  host_cfg.offset_s = host_rng.uniform(-0.5, 0.5);
  host_cfg.drift_ppm = host_rng.uniform(-20.0, 20.0);
  HostClockModel host_clock(host_cfg, tst0, opt.seed);

  // --- time server, captures, IMU --------------------------------------------------------------
  const auto t_imu = Clock::now();
  TimeServerSimConfig ts_cfg;
  ts_cfg.id_pps = rig.time_server.ids.pps;
  ts_cfg.id_imu_pulse = rig.time_server.ids.imu_pulse;
  ts_cfg.id_cam_fired = rig.time_server.ids.cam_fired;
  ts_cfg.id_status = rig.time_server.ids.status;
  ts_cfg.id_cam_trigger = rig.time_server.ids.cam_trigger;
  ts_cfg.imu_pulse_hz = rig.time_server.imu_pulse_hz;
  ts_cfg.frame_loss_probability = opt.can_loss_probability;
  Random ts_rng(opt.seed, "time-server-config");
  ts_cfg.pulse_seq_at_start = static_cast<std::uint32_t>(ts_rng.next_u64());
  ts_cfg.uptime_at_start_s = static_cast<std::uint32_t>(ts_rng.uniform(120.0, 7200.0));
  const TimeServerOutput ts = simulate_time_server(ts_cfg, tst0, tst_end, requests, opt.seed);

  // CAN log: what the host saw, in the order it saw it.
  std::vector<io::CanLogRecord> can_records;
  can_records.reserve(ts.frames.size());
  std::size_t first_logged_pulse = ts.imu_pulse_tst_us.size();
  std::size_t pulse_index = 0;
  for (const CanWireFrame& f : ts.frames) {
    const bool is_pulse = !f.host_to_ts && f.id == ts_cfg.id_imu_pulse;
    if (f.host_to_ts) {
      // candump logs the host's own frames when they are sent.
      can_records.push_back(to_log_record(f, host_clock.host_at(f.tst_us), rig.time_server.can_interface));
    } else if (!f.lost) {
      can_records.push_back(to_log_record(f, host_clock.can_receive(f.tst_us), rig.time_server.can_interface));
      if (is_pulse && first_logged_pulse == ts.imu_pulse_tst_us.size()) first_logged_pulse = pulse_index;
    } else {
      ++sum.can_frames_lost;
    }
    if (is_pulse) ++pulse_index;
  }
  std::stable_sort(can_records.begin(), can_records.end(),
                   [](const io::CanLogRecord& a, const io::CanLogRecord& b) { return a.host_ns < b.host_ns; });
  for (const auto& r : can_records) writer.write_can(r);
  sum.can_frames_logged = can_records.size();

  // The recorder starts imu.xbus with the answer to the first pulse it logged
  // (imu_pulse_pairing.hpp), so the IMU stream begins there.
  const Mti3SimConfig imu_cfg = imu_config_for(opt.seed, opt, rig);
  Mti3Simulator imu(imu_cfg, trajectory, opt.seed);
  const std::vector<TstUs> imu_pulses(ts.imu_pulse_tst_us.begin() + static_cast<long>(first_logged_pulse),
                                      ts.imu_pulse_tst_us.end());
  io::XbusFramer framer;
  io::XbusMessage msg;
  imu.run(imu_pulses, tst0, [&](const SerialChunk& chunk) {
    framer.push(chunk.bytes);
    std::uint64_t messages = 0;
    while (framer.next(msg)) ++messages;
    writer.write_imu_bytes(chunk.bytes, messages);
    sum.imu_messages += messages;
  });
  sum.imu_repeats = imu.repeats();
  sum.imu_skips = imu.skips();

  std::vector<CaptureEvent> captures;
  for (std::size_t i = 0; i < requests.size() && i < ts.cam_fired_tst_us.size(); ++i) {
    CaptureEvent e;
    e.capture_id = requests[i].capture_id;
    e.tst_us = ts.cam_fired_tst_us[i];  // the shutter instant, as TS_CAM_FIRED reports it
    e.lens_mask = requests[i].lens_mask;
    e.status = CaptureStatus::kNoImages;  // until the camera stage renders its images
    captures.push_back(e);
  }
  sum.seconds_imu_can = seconds_since(t_imu);
  progress.report(Stage::kImuCan, 1.0, opt.duration_s, "sim-s");

  // --- lidars ----------------------------------------------------------------------------------
  const auto t_lidar = Clock::now();
  Random lidar_cfg_rng(opt.seed, "lidar-config");
  std::vector<Rs16Simulator> lidars;
  std::vector<Rs16SimConfig> lidar_configs;
  std::vector<io::UdpEndpoint> src_msop, src_difop, dst_msop, dst_difop;
  lidars.reserve(2);
  for (std::size_t i = 0; i < 2; ++i) {
    const Rs16SimConfig cfg = lidar_config(rig, truth, i, lidar_cfg_rng);
    lidar_configs.push_back(cfg);
    lidars.emplace_back(cfg, trajectory, caster, opt.seed * 1000003u + i);
    const auto& l = rig.lidars[i];
    src_msop.push_back({cfg.difop.lidar_ip, l.msop_port});
    dst_msop.push_back({cfg.difop.host_ip, l.msop_port});
    src_difop.push_back({cfg.difop.lidar_ip, l.difop_port});
    dst_difop.push_back({cfg.difop.host_ip, l.difop_port});
  }
  // What the walk saw: every static return's voxel (only needed for visible_map.ply).
  HitVoxels hit_voxels;
  if (opt.write_map) {
    for (auto& lidar : lidars) lidar.set_static_hit_observer([&](const Eigen::Vector3d& p) { hit_voxels.add(p); });
  }
  std::vector<LidarDatagram> batch;
  std::uint16_t ip_id[2] = {0, 0};
  const double chunk_s = 1.0;
  for (double t = 0.0; t < opt.duration_s; t += chunk_s) {
    const double t1 = std::min(opt.duration_s, t + chunk_s);
    batch.clear();
    for (auto& lidar : lidars) lidar.run(t, t1, tst0, [&](const LidarDatagram& d) { batch.push_back(d); });
    std::stable_sort(batch.begin(), batch.end(),
                     [](const LidarDatagram& a, const LidarDatagram& b) { return a.sent_tst_us < b.sent_tst_us; });
    for (const LidarDatagram& d : batch) {
      const std::size_t i = d.lidar_index;
      const auto frame = io::build_udp_frame(d.is_difop ? src_difop[i] : src_msop[i],
                                             d.is_difop ? dst_difop[i] : dst_msop[i], d.payload, ip_id[i]++);
      writer.write_lidar_frame(host_clock.udp_receive(d.sent_tst_us), frame);
      ++(d.is_difop ? sum.difop_packets : sum.msop_packets)[i];
    }
    if (opt.write_map) hit_voxels.consolidate();
    progress.report(Stage::kLidars, t1 / opt.duration_s, t1, "sim-s");
  }
  for (const auto& lidar : lidars) sum.rays_cast += lidar.rays_cast();
  sum.seconds_lidar = seconds_since(t_lidar);

  // --- camera ----------------------------------------------------------------------------------
  const auto t_camera = Clock::now();
  const CameraStage camera{opt, caster, scene, people, truth.camera, trajectory, tst0, T_map_world};
  write_captures(camera, captures, writer, progress, sum);
  sum.seconds_camera = seconds_since(t_camera);

  // --- ground truth ----------------------------------------------------------------------------
  const auto t_gt = Clock::now();
  const fs::path root(opt.out_dir);
  fs::create_directories(root / bundle::kGroundTruthDir);
  {
    std::vector<io::TumPose> poses;
    const auto n = static_cast<long>(std::floor(opt.duration_s * kGtTrajectoryHz));
    poses.reserve(static_cast<std::size_t>(n) + 1);
    for (long k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / kGtTrajectoryHz;
      poses.push_back({tst_to_seconds(tst0 + seconds_to_tst(t)), T_map_world * trajectory.pose(t)});
    }
    io::write_tum((root / bundle::kGtTrajectory).string(), poses);
    sum.gt_poses = poses.size();
    writer.register_file(bundle::kGtTrajectory, poses.size());
  }
  {
    std::ofstream out(root / bundle::kGtExtrinsics);
    out << "# True mounting of every sensor in this simulated session (the manifest's rig holds the\n"
           "# nominal one). Same schema as firmware_config/rig.yaml.\n"
        << config::emit_rig_yaml(truth);
    if (!out) throw std::runtime_error((root / bundle::kGtExtrinsics).string() + ": write failed");
    out.close();
    writer.register_file(bundle::kGtExtrinsics, 1);
  }
  {
    // What no device tells: the clocks' true offsets and rates and each lidar's calibration, so
    // time-sync and calibration code can be scored against them.
    nlohmann::json sim;
    sim["scene"] = scene.name;
    sim["seed"] = opt.seed;
    sim["duration_s"] = opt.duration_s;
    sim["tst_origin_us"] = tst0;
    sim["host_clock"] = {{"offset_s", host_cfg.offset_s}, {"drift_ppm", host_cfg.drift_ppm}};
    sim["imu"] = {{"clock_drift_ppm", imu_cfg.clock_drift_ppm},
                  {"sample_time_fine_at_start", imu_cfg.sample_time_fine_at_start},
                  {"packet_counter_at_start", imu_cfg.packet_counter_at_start},
                  {"yaw_offset_rad", imu_cfg.yaw_offset_rad},
                  {"first_answered_pulse_index", first_logged_pulse},
                  {"repeats", sum.imu_repeats},
                  {"skips", sum.imu_skips}};
    nlohmann::json lidar_truth = nlohmann::json::array();
    for (const auto& c : lidar_configs) {
      lidar_truth.push_back({{"id", rig.lidars[c.lidar_index].id},
                             {"azimuth_phase_deg", c.azimuth_phase_deg},
                             {"vertical_angles_deg", c.vertical_angles_deg},
                             {"range_noise_sigma_m", c.range_noise_sigma_m}});
    }
    sim["lidars"] = lidar_truth;
    sim["time_server"] = {{"pulse_seq_at_start", ts_cfg.pulse_seq_at_start}, {"can_frames_lost", sum.can_frames_lost}};
    std::ofstream out(root / kGtSimulation);
    out << sim.dump(2) << "\n";
    if (!out) throw std::runtime_error((root / kGtSimulation).string() + ": write failed");
    out.close();
    writer.register_file(kGtSimulation, 1);
  }
  write_dynamic_tracks((root / bundle::kGtDynamic).string(), people, T_map_world, opt.duration_s, tst0);
  writer.register_file(bundle::kGtDynamic, people.size());
  progress.report(Stage::kTruth, 1.0, opt.duration_s, "sim-s");
  if (opt.write_map) {
    // Sampled in chunks (the same samples in the same order as sample_surfaces) so only the
    // cloud is held and the sampling reports progress; writing map.ply is the last tenth.
    io::PointCloud cloud, visible;
    // About the count: cells round up per face, the visibility test drops some samples.
    cloud.points.reserve(static_cast<std::size_t>(expected_map_samples));
    cloud.normals.reserve(static_cast<std::size_t>(expected_map_samples));
    const Eigen::Matrix3f R = T_map_world.rotation_matrix().cast<float>();
    const Eigen::Vector3f tr = T_map_world.translation().cast<float>();
    sample_surfaces_chunked(scene, opt.map_spacing_m, 1 << 20, [&](const SurfaceSamples& chunk) {
      for (std::size_t k = 0; k < chunk.points.size(); ++k) {
        cloud.points.push_back(R * chunk.points[k] + tr);
        cloud.normals.push_back(R * chunk.normals[k]);
        if (hit_voxels.contains(chunk.points[k])) {
          visible.points.push_back(cloud.points.back());
          visible.normals.push_back(cloud.normals.back());
        }
      }
      const auto n = static_cast<double>(cloud.points.size());
      progress.report(Stage::kMap, 0.9 * std::min(1.0, n / expected_map_samples), n, "samples");
    });
    io::write_ply((root / bundle::kGtMap).string(), cloud, io::PlyFormat::kBinaryLittleEndian);
    sum.gt_map_points = cloud.points.size();
    writer.register_file(bundle::kGtMap, cloud.points.size());
    io::write_ply((root / kGtVisibleMap).string(), visible, io::PlyFormat::kBinaryLittleEndian);
    sum.gt_visible_points = visible.points.size();
    writer.register_file(kGtVisibleMap, visible.points.size());
  }
  sum.seconds_ground_truth = seconds_since(t_gt);
  if (opt.write_map) progress.report(Stage::kMap, 1.0, static_cast<double>(sum.gt_map_points), "samples");

  writer.close();
  const auto& files = writer.manifest().files;
  auto bytes_of = [&](const char* f) { return files.count(f) ? files.at(f).bytes : 0; };
  sum.lidar_pcap_bytes = bytes_of(bundle::kLidarPcap);
  sum.imu_bytes = bytes_of(bundle::kImuXbus);
  sum.can_log_bytes = bytes_of(bundle::kCanLog);
  sum.map_bytes = bytes_of(bundle::kGtMap);
  sum.seconds_total = seconds_since(t_start);
  return sum;
}

}  // namespace armap::sim
