// emit_rig_yaml() writes what parse_rig_config() reads back to an equal config.
//
// Poses go through roll/pitch/yaw, so they are compared to 1e-12. Other doubles come back bit for
// bit; angles too when they came from a file, and within an ulp when they are arbitrary radians
// (degrees can be the coarser grid; see format_degrees).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "armap/config/rig_config.hpp"
#include "rig_test_support.hpp"

namespace armap::config {
namespace {

void expect_pose_equal(const Pose3d& a, const Pose3d& b, const std::string& what) {
  EXPECT_LT((a.translation() - b.translation()).cwiseAbs().maxCoeff(), 1e-12) << what;
  EXPECT_LT((a.rotation_matrix() - b.rotation_matrix()).cwiseAbs().maxCoeff(), 1e-12) << what;
}

void expect_rig_equal(const RigConfig& a, const RigConfig& b) {
  EXPECT_EQ(a.format_version, b.format_version);
  EXPECT_EQ(a.rig_name, b.rig_name);
  ASSERT_EQ(a.lidars.size(), b.lidars.size());
  for (std::size_t i = 0; i < a.lidars.size(); ++i) {
    SCOPED_TRACE("lidar " + std::to_string(i));
    const LidarConfig &x = a.lidars[i], &y = b.lidars[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.rpm, y.rpm);
    EXPECT_EQ(x.return_mode, y.return_mode);
    EXPECT_EQ(x.lidar_ip, y.lidar_ip);
    EXPECT_EQ(x.host_ip, y.host_ip);
    EXPECT_EQ(x.msop_port, y.msop_port);
    EXPECT_EQ(x.difop_port, y.difop_port);
    EXPECT_EQ(x.range_min_m, y.range_min_m);
    EXPECT_EQ(x.range_max_m, y.range_max_m);
    EXPECT_DOUBLE_EQ(x.scan_cut_azimuth_rad, y.scan_cut_azimuth_rad);
    for (std::size_t k = 0; k < x.nominal_vertical_angles_rad.size(); ++k) {
      EXPECT_DOUBLE_EQ(x.nominal_vertical_angles_rad[k], y.nominal_vertical_angles_rad[k]) << "laser " << k;
    }
    expect_pose_equal(x.T_base_lidar, y.T_base_lidar, "T_base_lidar");
  }
  const ImuConfig &p = a.imu, &q = b.imu;
  EXPECT_EQ(p.id, q.id);
  EXPECT_EQ(p.model, q.model);
  EXPECT_EQ(p.device, q.device);
  EXPECT_EQ(p.baud, q.baud);
  EXPECT_EQ(p.output_rate_hz, q.output_rate_hz);
  ASSERT_EQ(p.outputs.size(), q.outputs.size());
  for (std::size_t i = 0; i < p.outputs.size(); ++i) {
    EXPECT_EQ(p.outputs[i].name, q.outputs[i].name);
    EXPECT_EQ(p.outputs[i].data_id, q.outputs[i].data_id);
    EXPECT_EQ(p.outputs[i].rate_hz, q.outputs[i].rate_hz);
  }
  EXPECT_EQ(p.sync.function, q.sync.function);
  EXPECT_EQ(p.sync.line, q.sync.line);
  EXPECT_EQ(p.sync.polarity, q.sync.polarity);
  EXPECT_EQ(p.sync.delay_us, q.sync.delay_us);
  EXPECT_EQ(p.sample_time_fine_hz, q.sample_time_fine_hz);
  expect_pose_equal(p.T_base_imu, q.T_base_imu, "T_base_imu");

  const CameraConfig &c = a.camera, &d = b.camera;
  EXPECT_EQ(c.id, d.id);
  EXPECT_EQ(c.usb_vendor_id, d.usb_vendor_id);
  EXPECT_EQ(c.usb_product_id, d.usb_product_id);
  EXPECT_EQ(c.v4l2_device, d.v4l2_device);
  EXPECT_EQ(c.capture_timeout_ms, d.capture_timeout_ms);
  ASSERT_EQ(c.lenses.size(), d.lenses.size());
  for (std::size_t i = 0; i < c.lenses.size(); ++i) {
    SCOPED_TRACE("lens " + std::to_string(i));
    const LensConfig &x = c.lenses[i], &y = d.lenses[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.model, y.model);
    const KannalaBrandt &k = x.intrinsics, &l = y.intrinsics;
    EXPECT_EQ(k.fx, l.fx);
    EXPECT_EQ(k.fy, l.fy);
    EXPECT_EQ(k.cx, l.cx);
    EXPECT_EQ(k.cy, l.cy);
    EXPECT_EQ(k.k1, l.k1);
    EXPECT_EQ(k.k2, l.k2);
    EXPECT_EQ(k.k3, l.k3);
    EXPECT_EQ(k.k4, l.k4);
    expect_pose_equal(x.T_base_cam, y.T_base_cam, "T_base_cam");
  }

  const TimeServerConfig &s = a.time_server, &t = b.time_server;
  EXPECT_EQ(s.can_interface, t.can_interface);
  EXPECT_EQ(s.bitrate, t.bitrate);
  EXPECT_EQ(s.ids.pps, t.ids.pps);
  EXPECT_EQ(s.ids.imu_pulse, t.ids.imu_pulse);
  EXPECT_EQ(s.ids.cam_fired, t.ids.cam_fired);
  EXPECT_EQ(s.ids.status, t.ids.status);
  EXPECT_EQ(s.ids.cam_trigger, t.ids.cam_trigger);
  EXPECT_EQ(s.imu_pulse_hz, t.imu_pulse_hz);
  EXPECT_EQ(s.cam_fire_timeout_ms, t.cam_fire_timeout_ms);

  EXPECT_EQ(a.daemon.bundle_root, b.daemon.bundle_root);
  EXPECT_EQ(a.daemon.udp_receive_buffer_bytes, b.daemon.udp_receive_buffer_bytes);
  EXPECT_EQ(a.daemon.dds_domain_id, b.daemon.dds_domain_id);
  EXPECT_EQ(a.daemon.status_rate_hz, b.daemon.status_rate_hz);
  EXPECT_EQ(a.daemon.watchdog_period_ms, b.daemon.watchdog_period_ms);
  EXPECT_EQ(a.daemon.dds_interface, b.daemon.dds_interface);
  EXPECT_EQ(a.daemon.lock_memory, b.daemon.lock_memory);
  EXPECT_EQ(a.daemon.fsync_period_ms, b.daemon.fsync_period_ms);
  EXPECT_EQ(a.daemon.min_free_disk_mb, b.daemon.min_free_disk_mb);
  EXPECT_EQ(a.daemon.recorder_backlog_s, b.daemon.recorder_backlog_s);
  const auto threads = [](const DaemonThreads& dt) {
    return std::vector<ThreadConfig>{dt.lidar_receive, dt.can, dt.imu, dt.camera, dt.pipeline, dt.recorder, dt.dds};
  };
  const auto ta = threads(a.daemon.threads), tb = threads(b.daemon.threads);
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].rt_priority, tb[i].rt_priority) << i;
    EXPECT_EQ(ta[i].cpus, tb[i].cpus) << i;
  }
  EXPECT_EQ(s.transport, t.transport);
  EXPECT_EQ(s.unix_address, t.unix_address);
  EXPECT_EQ(s.unix_peer_address, t.unix_peer_address);
  EXPECT_EQ(a.camera.backend, b.camera.backend);
  EXPECT_EQ(a.camera.directory, b.camera.directory);
}

RigConfig reparse(const RigConfig& rig) {
  const std::string text = emit_rig_yaml(rig);
  try {
    return parse_rig_config(text, "emitted.yaml");
  } catch (const RigConfigError& e) {
    ADD_FAILURE() << e.what() << "\n--- emitted text ---\n" << text;
    return {};
  }
}

TEST(RigRoundTrip, RealRigFile) {
  const RigConfig rig = load_rig_config(testing::real_rig_path());
  const RigConfig back = reparse(rig);
  expect_rig_equal(rig, back);
  // Angles that came from a file survive bit for bit.
  ASSERT_EQ(back.lidars.size(), rig.lidars.size());
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
    EXPECT_EQ(back.lidars[i].nominal_vertical_angles_rad, rig.lidars[i].nominal_vertical_angles_rad);
    EXPECT_EQ(back.lidars[i].scan_cut_azimuth_rad, rig.lidars[i].scan_cut_azimuth_rad);
  }
  // A second pass changes nothing at all: the emitted text is a fixed point.
  EXPECT_EQ(emit_rig_yaml(reparse(back)), emit_rig_yaml(back));
}

TEST(RigRoundTrip, DaemonKeysOtherThanTheDefaults) {
  RigConfig rig = load_rig_config(testing::real_rig_path());
  rig.daemon.dds_interface = "lo";
  rig.daemon.lock_memory = false;
  rig.daemon.fsync_period_ms = 250;
  rig.daemon.min_free_disk_mb = 10;
  rig.daemon.recorder_backlog_s = 2.5;
  rig.daemon.threads.pipeline = {20, {0, 1}};
  rig.time_server.transport = CanTransportKind::kUnix;
  rig.time_server.unix_address = "/tmp/armap can.sock";
  rig.camera.backend = CameraBackendKind::kDirectory;
  rig.camera.directory = "/tmp/replay images";
  expect_rig_equal(rig, reparse(rig));
}

TEST(RigRoundTrip, EmittedTextUsesTheFileConventions) {
  const std::string text = emit_rig_yaml(load_rig_config(testing::real_rig_path()));
  EXPECT_NE(text.find("    pps: 0x080\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    cam_trigger: 0x090\n"), std::string::npos) << text;
  EXPECT_NE(text.find("data_id: 0xE020"), std::string::npos) << text;
  EXPECT_NE(text.find("usb_vendor_id: 0x2e1a\n"), std::string::npos) << text;
  // Degrees, not radians: the tilted lidar's pitch reads as (about) 25.
  const std::size_t tilt = text.find("rpy_deg: [0.0, 25");
  EXPECT_NE(tilt, std::string::npos) << text;
  EXPECT_NE(text.find("nominal_vertical_angles_deg: [-15.0, -13.0,"), std::string::npos) << text;
  EXPECT_NE(text.find("lidar_ip: 192.168.1.200\n"), std::string::npos) << text;
}

// ---- randomised rigs ------------------------------------------------------------------------------

class RandomRig {
 public:
  explicit RandomRig(std::uint64_t seed) : rng_(seed) {}

  RigConfig make() {
    RigConfig rig;
    rig.rig_name = pick_string();
    const int n_lidars = uniform_int(1, 4);
    for (int i = 0; i < n_lidars; ++i) rig.lidars.push_back(lidar(i));
    rig.imu = imu();
    rig.camera = camera();
    rig.time_server = time_server();
    rig.imu.output_rate_hz = rig.time_server.imu_pulse_hz;  // the loader ties them (SendLatest)
    rig.daemon.bundle_root = pick_string();
    rig.daemon.udp_receive_buffer_bytes = uniform_int(65536, 1 << 30);
    rig.daemon.dds_domain_id = uniform_int(0, 232);
    rig.daemon.status_rate_hz = uniform(1e-3, 100.0);
    rig.daemon.watchdog_period_ms = uniform_int(1, 3'600'000);
    return rig;
  }

 private:
  int uniform_int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double deg(double lo, double hi) { return uniform(lo, hi) * std::numbers::pi / 180.0; }

  // Strings that need quoting in YAML are mixed in on purpose.
  std::string pick_string() {
    static const std::vector<std::string> kStrings = {
        "backpack-01",   "rig with spaces", "123",        "yes",      "null", "a: b", "#hash",
        "quote\"inside", "back\\slash",     "ünïcode",    "-dash",    "0x10", "~",    "1.5",
        "[bracket",      "tab\there",       "/srv/scans", "trailing "};
    return kStrings[static_cast<std::size_t>(uniform_int(0, static_cast<int>(kStrings.size()) - 1))] +
           (uniform_int(0, 1) ? std::to_string(next_id_++) : "");
  }
  // Ids are restricted to letters, digits, '_' and '-' (they name frames and files): mix all four.
  std::string unique_id(const std::string& stem) {
    static const std::vector<std::string> kParts = {"A", "z", "-", "_", "9", "Lidar", "x-1", "_b"};
    return stem + kParts[static_cast<std::size_t>(uniform_int(0, static_cast<int>(kParts.size()) - 1))] +
           std::to_string(next_id_++);
  }

  Pose3d pose() {
    // Any rotation, drawn uniformly; the emitter writes it as roll/pitch/yaw.
    Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
    return {q.normalized(), Eigen::Vector3d(uniform(-10, 10), uniform(-10, 10), uniform(-10, 10))};
  }

  // A unicast host address (the loader refuses 0.x.x.x, multicast and reserved ones).
  std::string ip() {
    return std::to_string(uniform_int(1, 223)) + "." + std::to_string(uniform_int(0, 255)) + "." +
           std::to_string(uniform_int(0, 255)) + "." + std::to_string(uniform_int(0, 255));
  }

  LidarConfig lidar(int index) {
    LidarConfig c;
    c.id = unique_id("lidar");
    c.model = "RS-16";
    c.rpm = std::array<int, 3>{300, 600, 1200}[static_cast<std::size_t>(uniform_int(0, 2))];
    c.return_mode = static_cast<ReturnMode>(uniform_int(0, 2));
    c.lidar_ip = ip();
    do {
      c.host_ip = ip();
    } while (c.host_ip == c.lidar_ip);
    // Distinct ports across lidars: each lidar gets its own block of 100.
    c.msop_port = static_cast<std::uint16_t>(1000 + 200 * index + uniform_int(0, 99));
    c.difop_port = static_cast<std::uint16_t>(1100 + 200 * index + uniform_int(0, 99));
    c.range_min_m = uniform(0.0, 100.0);
    c.range_max_m = uniform(c.range_min_m + 1e-6, 200.0);
    c.scan_cut_azimuth_rad = deg(0.0, 360.0);
    for (double& a : c.nominal_vertical_angles_rad) a = deg(-30.0, 30.0);
    c.T_base_lidar = pose();
    return c;
  }

  ImuConfig imu() {
    ImuConfig c;
    c.id = unique_id("imu");
    c.model = "MTi-3";
    c.device = pick_string();
    c.baud = std::array<int, 4>{9600, 115200, 460800, 921600}[static_cast<std::size_t>(uniform_int(0, 3))];
    const int n = uniform_int(1, 32);
    for (int i = 0; i < n; ++i) {
      // Distinct data ids: i in the high byte.
      c.outputs.push_back({pick_string(), static_cast<std::uint16_t>((i << 8) | uniform_int(0, 255)),
                           static_cast<std::uint16_t>(uniform_int(1, 0xFFFF))});
    }
    c.sync.polarity =
        std::array<const char*, 3>{"rising", "falling", "both"}[static_cast<std::size_t>(uniform_int(0, 2))];
    c.sync.delay_us = static_cast<std::uint32_t>(100 * uniform_int(0, 60000));
    c.sample_time_fine_hz = uniform_int(1, 1'000'000);
    c.T_base_imu = pose();
    return c;
  }

  CameraConfig camera() {
    CameraConfig c;
    c.id = unique_id("cam");
    c.usb_vendor_id = static_cast<std::uint16_t>(uniform_int(0, 0xFFFF));
    c.usb_product_id = static_cast<std::uint16_t>(uniform_int(0, 0xFFFF));
    c.v4l2_device = pick_string();
    c.capture_timeout_ms = uniform_int(1, 600'000);
    const int n = uniform_int(1, 8);
    for (int i = 0; i < n; ++i) {
      LensConfig lens;
      lens.id = unique_id("lens");
      lens.width = uniform_int(2, 65535);
      lens.height = uniform_int(2, 65535);
      lens.model = "kannala_brandt";
      lens.intrinsics = {
          uniform(1e-3, 1e4), uniform(1e-3, 1e4), uniform(0.5, lens.width - 0.5), uniform(0.5, lens.height - 0.5),
          uniform(-1, 1),     uniform(-1, 1),     uniform(-1e-3, 1e-3),           uniform(-1e-6, 1e-6)};
      lens.T_base_cam = pose();
      c.lenses.push_back(lens);
    }
    return c;
  }

  TimeServerConfig time_server() {
    TimeServerConfig c;
    c.can_interface = pick_string();
    c.bitrate = std::array<int, 3>{125000, 500000, 1000000}[static_cast<std::size_t>(uniform_int(0, 2))];
    // Five distinct 11-bit ids.
    std::vector<int> ids(0x800);
    for (int i = 0; i < 0x800; ++i) ids[static_cast<std::size_t>(i)] = i;
    std::shuffle(ids.begin(), ids.end(), rng_);
    c.ids = {static_cast<std::uint16_t>(ids[0]), static_cast<std::uint16_t>(ids[1]), static_cast<std::uint16_t>(ids[2]),
             static_cast<std::uint16_t>(ids[3]), static_cast<std::uint16_t>(ids[4])};
    c.imu_pulse_hz = uniform_int(1, 1000);
    c.cam_fire_timeout_ms = uniform_int(5, 10'000);
    return c;
  }

  std::mt19937_64 rng_;
  int next_id_ = 0;
};

TEST(RigRoundTrip, RandomisedRigs) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const RigConfig rig = RandomRig(seed).make();
    expect_rig_equal(rig, reparse(rig));
    if (::testing::Test::HasFailure()) break;  // one failing seed is enough to debug
  }
}

TEST(RigRoundTrip, AnglesNearTheLimitsStayExact) {
  RigConfig rig = load_rig_config(testing::real_rig_path());
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> ulps(-4, 4);
  for (int trial = 0; trial < 200; ++trial) {
    // Exactly +-30 deg and a few ulps inside, where a sloppy degree conversion would step outside.
    for (double& a : rig.lidars[0].nominal_vertical_angles_rad) {
      const double limit = (trial % 2 ? 30.0 : -30.0) * std::numbers::pi / 180.0;
      a = limit;
      for (int u = std::abs(ulps(rng)); u > 0; --u) a = std::nextafter(a, 0.0);
    }
    rig.lidars[0].scan_cut_azimuth_rad = std::nextafter(2 * std::numbers::pi, 0.0);
    const RigConfig back = reparse(rig);
    ASSERT_FALSE(back.lidars.empty());
    for (std::size_t k = 0; k < 16; ++k) {
      EXPECT_DOUBLE_EQ(back.lidars[0].nominal_vertical_angles_rad[k], rig.lidars[0].nominal_vertical_angles_rad[k]);
    }
    EXPECT_DOUBLE_EQ(back.lidars[0].scan_cut_azimuth_rad, rig.lidars[0].scan_cut_azimuth_rad);
  }
}

}  // namespace
}  // namespace armap::config
