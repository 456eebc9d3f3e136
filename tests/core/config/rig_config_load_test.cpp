// The repo's firmware_config/rig.yaml loads and says what rig.md says.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "armap/config/rig_config.hpp"
#include "rig_test_support.hpp"

namespace armap::config {
namespace {

using testing::real_rig_path;

constexpr double kDeg = std::numbers::pi / 180.0;

class RealRig : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rig_ = new RigConfig(load_rig_config(real_rig_path())); }
  static void TearDownTestSuite() {
    delete rig_;
    rig_ = nullptr;
  }
  static const RigConfig& rig() { return *rig_; }

 private:
  static RigConfig* rig_;
};

RigConfig* RealRig::rig_ = nullptr;

void expect_vector_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance) {
  EXPECT_LT((actual - expected).norm(), tolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

TEST_F(RealRig, TopLevel) {
  EXPECT_EQ(rig().format_version, 1);
  EXPECT_EQ(rig().rig_name, "backpack-01");
  EXPECT_EQ(rig().source_name, real_rig_path());
}

TEST_F(RealRig, LidarsMatchRigMd) {
  ASSERT_EQ(rig().lidars.size(), 2u);
  EXPECT_EQ(rig().lidar_index("lidar_h"), 0);
  EXPECT_EQ(rig().lidar_index("lidar_t"), 1);
  EXPECT_EQ(rig().lidar_index("lidar_x"), -1);

  const LidarConfig& h = rig().lidars[0];
  const LidarConfig& t = rig().lidars[1];
  EXPECT_EQ(h.id, "lidar_h");
  EXPECT_EQ(t.id, "lidar_t");
  for (const LidarConfig* l : {&h, &t}) {
    EXPECT_EQ(l->model, "RS-16");
    EXPECT_EQ(l->rpm, 600);                             // 10 Hz
    EXPECT_EQ(l->return_mode, ReturnMode::kStrongest);  // single return
    EXPECT_EQ(l->host_ip, "192.168.1.102");
    EXPECT_DOUBLE_EQ(l->range_min_m, 0.4);
    EXPECT_DOUBLE_EQ(l->range_max_m, 150.0);
    EXPECT_DOUBLE_EQ(l->scan_cut_azimuth_rad, 0.0);
    // RS-16 laser order: 0..7 look down -15..-1 deg, 8..15 look up 15..1 deg.
    EXPECT_NEAR(l->nominal_vertical_angles_rad[0], -15 * kDeg, 1e-15);
    EXPECT_NEAR(l->nominal_vertical_angles_rad[7], -1 * kDeg, 1e-15);
    EXPECT_NEAR(l->nominal_vertical_angles_rad[8], 15 * kDeg, 1e-15);
    EXPECT_NEAR(l->nominal_vertical_angles_rad[15], 1 * kDeg, 1e-15);
  }
  EXPECT_EQ(h.lidar_ip, "192.168.1.200");
  EXPECT_EQ(h.msop_port, 6699);
  EXPECT_EQ(h.difop_port, 7788);
  EXPECT_EQ(t.lidar_ip, "192.168.1.201");
  EXPECT_EQ(t.msop_port, 6700);
  EXPECT_EQ(t.difop_port, 7789);
}

TEST_F(RealRig, LidarMountingsMatchRigMd) {
  const Pose3d& h = rig().lidars[0].T_base_lidar;
  expect_vector_near(h.translation(), {0.05, 0.0, 0.35}, 1e-15);
  EXPECT_LT((h.rotation_matrix() - Eigen::Matrix3d::Identity()).norm(), 1e-15);

  const Pose3d& t = rig().lidars[1].T_base_lidar;
  expect_vector_near(t.translation(), {0.12, 0.0, 0.20}, 1e-15);
  // Pitch +25 deg turns the lidar's x axis down toward -z; its y axis stays on base y.
  const Eigen::Vector3d x_in_base = t.rotation() * Eigen::Vector3d::UnitX();
  expect_vector_near(x_in_base, {std::cos(25 * kDeg), 0.0, -std::sin(25 * kDeg)}, 1e-12);
  EXPECT_LT(x_in_base.z(), 0.0);
  expect_vector_near(t.rotation() * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(), 1e-12);
  expect_vector_near(t.rpy(), {0.0, 25 * kDeg, 0.0}, 1e-12);
}

TEST_F(RealRig, ImuMatchesRigMd) {
  const ImuConfig& imu = rig().imu;
  EXPECT_EQ(imu.id, "imu");
  EXPECT_EQ(imu.model, "MTi-3");
  EXPECT_EQ(imu.device, "/dev/armap-imu");
  EXPECT_EQ(imu.baud, 115200);
  EXPECT_EQ(imu.output_rate_hz, 100);
  EXPECT_EQ(imu.sync.function, "send_latest");
  EXPECT_EQ(imu.sync.line, "in1");
  EXPECT_EQ(imu.sync.polarity, "rising");
  EXPECT_EQ(imu.sync.delay_us, 0u);
  EXPECT_EQ(imu.sample_time_fine_hz, 10000);
  // rig.md "IMU behaviour": PacketCounter, SampleTimeFine, Quaternion, Acceleration, RateOfTurn, StatusWord.
  const std::vector<std::pair<std::string, std::uint16_t>> expected = {
      {"PacketCounter", 0x1020}, {"SampleTimeFine", 0x1060}, {"Quaternion", 0x2010},
      {"Acceleration", 0x4020},  {"RateOfTurn", 0x8020},     {"StatusWord", 0xE020}};
  ASSERT_EQ(imu.outputs.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(imu.outputs[i].name, expected[i].first);
    EXPECT_EQ(imu.outputs[i].data_id, expected[i].second);
  }
  EXPECT_EQ(imu.outputs[0].rate_hz, 0xFFFF);
  EXPECT_EQ(imu.outputs[2].rate_hz, 100);
  // base is the IMU frame.
  EXPECT_LT((imu.T_base_imu.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
}

TEST_F(RealRig, CameraLensesMatchRigMd) {
  const CameraConfig& cam = rig().camera;
  EXPECT_EQ(cam.id, "cam360");
  EXPECT_EQ(cam.usb_vendor_id, 0x2e1a);
  EXPECT_EQ(cam.usb_product_id, 0x0002);
  EXPECT_EQ(cam.v4l2_device, "/dev/video0");
  ASSERT_EQ(cam.lenses.size(), 4u);
  for (std::size_t i = 0; i < cam.lenses.size(); ++i) {
    SCOPED_TRACE("lens " + std::to_string(i));
    const LensConfig& lens = cam.lenses[i];
    EXPECT_EQ(lens.id, "cam" + std::to_string(i));
    EXPECT_EQ(lens.width, 2304);
    EXPECT_EQ(lens.height, 3840);
    EXPECT_EQ(lens.model, "kannala_brandt");
    const KannalaBrandt& k = lens.intrinsics;
    EXPECT_DOUBLE_EQ(k.fx, 930.0);
    EXPECT_DOUBLE_EQ(k.fy, 930.0);
    EXPECT_DOUBLE_EQ(k.cx, 1152.0);
    EXPECT_DOUBLE_EQ(k.cy, 1920.0);
    EXPECT_DOUBLE_EQ(k.k1, 0.02);
    EXPECT_DOUBLE_EQ(k.k2, -0.01);
    EXPECT_DOUBLE_EQ(k.k3, 0.003);
    EXPECT_DOUBLE_EQ(k.k4, -0.0005);

    expect_vector_near(lens.T_base_cam.translation(), {0.0, 0.0, 0.55}, 1e-15);
    // Optical frame: z forward, x right, y down. The ring looks out horizontally at yaw 0/90/180/270.
    const Eigen::Vector3d z = lens.T_base_cam.rotation() * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(z.z(), 0.0, 1e-12) << "optical axis not horizontal";
    EXPECT_NEAR(z.norm(), 1.0, 1e-12);
    const double yaw = std::atan2(z.y(), z.x());
    const double expected_yaw = static_cast<double>(i) * 90.0 * kDeg;
    EXPECT_NEAR(std::remainder(yaw - expected_yaw, 2 * std::numbers::pi), 0.0, 1e-12)
        << "optical axis yaw " << yaw / kDeg;
    // Image "down" is base down, so the images are upright.
    expect_vector_near(lens.T_base_cam.rotation() * Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ(), 1e-12);
  }
}

TEST_F(RealRig, TimeServerMatchesRigMd) {
  const TimeServerConfig& ts = rig().time_server;
  EXPECT_EQ(ts.can_interface, "can0");
  EXPECT_EQ(ts.bitrate, 500000);
  EXPECT_EQ(ts.ids.pps, 0x080);
  EXPECT_EQ(ts.ids.imu_pulse, 0x081);
  EXPECT_EQ(ts.ids.cam_fired, 0x082);
  EXPECT_EQ(ts.ids.status, 0x083);
  EXPECT_EQ(ts.ids.cam_trigger, 0x090);
  EXPECT_EQ(ts.imu_pulse_hz, 100);
  EXPECT_EQ(ts.cam_fire_timeout_ms, 50);
}

TEST_F(RealRig, Daemon) {
  const DaemonConfig& d = rig().daemon;
  EXPECT_EQ(d.bundle_root, "/srv/scans");
  EXPECT_EQ(d.udp_receive_buffer_bytes, 8388608);
  EXPECT_EQ(d.dds_domain_id, 0);
  EXPECT_DOUBLE_EQ(d.status_rate_hz, 5.0);
  EXPECT_EQ(d.watchdog_period_ms, 2500);
}

TEST(RigConfig, ReturnModeNamesRoundTrip) {
  for (ReturnMode mode : {ReturnMode::kStrongest, ReturnMode::kLast, ReturnMode::kDual}) {
    EXPECT_EQ(return_mode_from_string(to_string(mode)), mode);
  }
  EXPECT_EQ(return_mode_from_string("first"), std::nullopt);
}

// ---- files that cannot be read ------------------------------------------------------------------

std::string load_error(const std::string& path) {
  try {
    load_rig_config(path);
  } catch (const RigConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was accepted";
  return "";
}

TEST(LoadRigConfig, MissingFileNamesTheFile) {
  const std::string path = "/nonexistent/armap/rig.yaml";
  EXPECT_EQ(load_error(path), path + ": cannot open the rig file: No such file or directory");
}

TEST(LoadRigConfig, DirectoryNamesTheFile) {
  const std::string path = std::filesystem::temp_directory_path().string();
  EXPECT_EQ(load_error(path), path + ": cannot read the rig file: it is a directory");
}

TEST(LoadRigConfig, UnreadableFileNamesTheFile) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("armap_rig_unreadable_" + std::to_string(getpid()) + ".yaml"))
          .string();
  { std::ofstream(path) << testing::real_rig_text(); }
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  if (::access(path.c_str(), R_OK) == 0) {
    std::filesystem::remove(path);
    GTEST_SKIP() << "running with privileges that read mode-000 files";
  }
  EXPECT_EQ(load_error(path), path + ": cannot open the rig file: Permission denied");
  std::filesystem::remove(path);
}

TEST(LoadRigConfig, ErrorsInAFileNameItsPath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("armap_rig_bad_" + std::to_string(getpid()) + ".yaml")).string();
  const std::string text = testing::replace_once(testing::real_rig_text(), "baud: 115200", "baud: 115201");
  { std::ofstream(path) << text; }
  const std::string message = load_error(path);
  std::filesystem::remove(path);
  EXPECT_EQ(message.rfind(path + ":" + std::to_string(testing::line_of(text, "baud: 115201")) + ": imu.baud: ", 0), 0u)
      << message;
}

}  // namespace
}  // namespace armap::config
