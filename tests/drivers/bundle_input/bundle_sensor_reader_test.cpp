// BundleSensorReader on simulated bundles made here (sim/scan). The IMU truth is the simulator's
// own: the test runs the MTi-3 model again with the session's configuration (sim::imu_config_for)
// and checks it reproduces the bundle's SampleTimeFine values before comparing stamps with the
// true sample instants.
#include "armap/bundle_input/bundle_sensor_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/sim/sensors/mti3_simulator.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/scan/scan_simulation.hpp"
#include "armap/sim/world/scene.hpp"
#include "armap/sim/scan/session_imu.hpp"
#include "armap/sim/sensors/time_server_simulator.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/test/sim_bundle.hpp"

namespace armap::bundle_input {
namespace {

namespace fs = std::filesystem;
constexpr double kDurationS = 20.0;
constexpr std::uint64_t kSeed = 3;

// The true instant of every IMU message's sample, by PacketCounter, from the simulator's MTi-3 run
// again with the session's configuration (scan_simulation.cpp "time server, captures, IMU").
struct ImuTruth {
  std::map<std::uint16_t, std::pair<std::uint32_t, double>> by_counter;  // -> (SampleTimeFine, TST us)
};

ImuTruth imu_truth(const sim::ScanSimulationOptions& o, const sim::ScanSimulationSummary& sum) {
  const config::RigConfig rig = config::load_rig_config(config::default_rig_path());
  const sim::Scene scene = sim::load_scene(sim::scene_path(o.scene));
  const sim::OperatorTrajectory trajectory(scene, o.seed, o.duration_s);
  sim::TimeServerSimConfig ts_cfg;
  ts_cfg.imu_pulse_hz = rig.time_server.imu_pulse_hz;
  ts_cfg.frame_loss_probability = o.can_loss_probability;
  const TstUs tst0 = sum.tst_origin_us;
  const auto ts = sim::simulate_time_server(ts_cfg, tst0, tst0 + seconds_to_tst(o.duration_s), {}, o.seed);
  // The IMU answers from the first logged pulse on; the bundle's simulation.json says which.
  std::ifstream sj(o.out_dir + "/ground_truth/simulation.json");
  const auto first = nlohmann::json::parse(sj).at("imu").at("first_answered_pulse_index").get<std::ptrdiff_t>();
  sim::Mti3Simulator imu(sim::imu_config_for(o.seed, o, rig), trajectory, o.seed);
  const std::vector<TstUs> pulses(ts.imu_pulse_tst_us.begin() + first, ts.imu_pulse_tst_us.end());
  imu.run(pulses, tst0, [](const sim::SerialChunk&) {});
  ImuTruth t;
  for (const auto& m : imu.truth())
    t.by_counter[m.packet_counter] = {m.sample_time_fine, static_cast<double>(tst0) + m.sample_t_s * 1e6};
  return t;
}

struct ReadSummary {
  std::vector<std::size_t> scans_per_lidar;
  std::vector<std::vector<TstUs>> scan_stamps;
  std::uint64_t imu = 0, captures = 0, complete_scans = 0, incomplete_scans = 0;
  std::uint64_t imu_matched = 0, imu_stf_mismatch = 0, imu_outside_bound = 0, imu_not_monotonic = 0;
  std::uint64_t host_order_violations = 0;
  double imu_max_err_us = 0, imu_rms_err_us = 0;
  double imu_max_err_pinned_us = 0;  // samples whose bound is < 1 ms
  std::uint64_t imu_pinned = 0;
};

ReadSummary read_all(BundleSensorReader& reader, const ImuTruth* truth) {
  ReadSummary s;
  s.scans_per_lidar.assign(reader.rig().lidars.size(), 0);
  s.scan_stamps.resize(reader.rig().lidars.size());
  SensorEvent e;
  HostNs last_host = std::numeric_limits<HostNs>::min();
  TstUs last_imu = std::numeric_limits<TstUs>::min();
  double sum_sq = 0;
  double last_progress = 0;
  while (reader.next(e)) {
    if (e.host_ns < last_host) ++s.host_order_violations;
    last_host = std::max(last_host, e.host_ns);
    EXPECT_GE(reader.progress(), last_progress);
    last_progress = reader.progress();
    switch (e.kind) {
      case SensorEvent::Kind::kScan:
        ++s.scans_per_lidar.at(e.scan.lidar_id);
        s.scan_stamps[e.scan.lidar_id].push_back(e.scan.stamp_tst_us);
        ++(e.scan.complete ? s.complete_scans : s.incomplete_scans);
        break;
      case SensorEvent::Kind::kImu: {
        ++s.imu;
        if (e.imu.tst_us <= last_imu) ++s.imu_not_monotonic;
        last_imu = e.imu.tst_us;
        if (!truth) break;
        const auto it = truth->by_counter.find(e.imu.packet_counter);
        if (it == truth->by_counter.end()) break;
        ++s.imu_matched;
        if (it->second.first != e.imu.sample_time_fine) {
          ++s.imu_stf_mismatch;
          break;
        }
        const double err = static_cast<double>(e.imu.tst_us) - it->second.second;
        if (std::abs(err) > e.imu_stamp_uncertainty_us + 2.0) ++s.imu_outside_bound;
        s.imu_max_err_us = std::max(s.imu_max_err_us, std::abs(err));
        sum_sq += err * err;
        if (e.imu_stamp_uncertainty_us < 1000.0) {
          ++s.imu_pinned;
          s.imu_max_err_pinned_us = std::max(s.imu_max_err_pinned_us, std::abs(err));
        }
        break;
      }
      case SensorEvent::Kind::kCapture:
        ++s.captures;
        break;
    }
  }
  if (s.imu_matched) s.imu_rms_err_us = std::sqrt(sum_sq / static_cast<double>(s.imu_matched));
  EXPECT_EQ(reader.progress(), 1.0);
  return s;
}

class BundleSensorReaderTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new test::ScratchDir("bundle-input");
    options_ = test::office_options(scratch_->path("office"), kSeed, kDurationS);
    summary_ = sim::run_scan_simulation(options_);
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  static std::string copy_bundle(const std::string& name) {
    const std::string dst = scratch_->path(name);
    fs::copy(options_.out_dir, dst, fs::copy_options::recursive);
    return dst;
  }
  static test::ScratchDir* scratch_;
  static sim::ScanSimulationOptions options_;
  static sim::ScanSimulationSummary summary_;
};
test::ScratchDir* BundleSensorReaderTest::scratch_ = nullptr;
sim::ScanSimulationOptions BundleSensorReaderTest::options_;
sim::ScanSimulationSummary BundleSensorReaderTest::summary_;

TEST_F(BundleSensorReaderTest, ImuStampsMatchTheSimulatedSampleTimes) {
  const ImuTruth truth = imu_truth(options_, summary_);
  BundleSensorReader reader(options_.out_dir);
  const ReadSummary s = read_all(reader, &truth);
  // Every message but the corrupt one and those answering pulses before the first TS_PPS.
  EXPECT_GT(s.imu, summary_.imu_messages - summary_.imu_repeats - 120);
  EXPECT_EQ(s.imu_matched, s.imu);
  EXPECT_EQ(s.imu_stf_mismatch, 0u);  // the replayed model is the one that wrote the bundle
  EXPECT_EQ(s.imu_outside_bound, 0u);
  EXPECT_EQ(s.imu_not_monotonic, 0u);
  // Half an internal period (5 ms) is the most SendLatest's information can leave open.
  EXPECT_LE(s.imu_max_err_us, 5002.0);
  // Where the answers have pinned the clock (bound < 1 ms) the stamps are within it.
  EXPECT_LT(s.imu_max_err_pinned_us, 1000.0);
  const BundleInputStats& st = reader.stats();
  EXPECT_EQ(st.imu.stamped, s.imu);
  EXPECT_EQ(st.imu.repeats, summary_.imu_repeats);
  EXPECT_EQ(st.imu_clock.resets, 0u);
  std::printf(
      "imu: %llu stamped, max error %.0f us, rms %.0f us, %llu pinned (bound < 1 ms) with max %.0f us, "
      "rate %.1f ppm, undated %llu, by sequence %llu\n",
      static_cast<unsigned long long>(s.imu), s.imu_max_err_us, s.imu_rms_err_us,
      static_cast<unsigned long long>(s.imu_pinned), s.imu_max_err_pinned_us, st.imu_clock.rate_ppm,
      static_cast<unsigned long long>(st.imu.undated), static_cast<unsigned long long>(st.imu.pulse_by_sequence));
}

TEST_F(BundleSensorReaderTest, ScansComeAtTenHertzPerLidarInHostOrder) {
  BundleSensorReader reader(options_.out_dir);
  const ReadSummary s = read_all(reader, nullptr);
  EXPECT_EQ(s.host_order_violations, 0u);
  ASSERT_EQ(s.scans_per_lidar.size(), 2u);
  const TstUs tst0 = summary_.tst_origin_us;
  for (std::size_t l = 0; l < 2; ++l) {
    SCOPED_TRACE(l);
    // 600 rpm (rig.yaml): 10 rotations a second, plus the partial ones at start and end.
    EXPECT_NEAR(static_cast<double>(s.scans_per_lidar[l]), 10.0 * kDurationS, 2.0);
    const auto& st = s.scan_stamps[l];
    ASSERT_GT(st.size(), 10u);
    for (std::size_t i = 0; i < st.size(); ++i) {
      EXPECT_GE(st[i], tst0 - 100'000);
      EXPECT_LE(st[i], tst0 + seconds_to_tst(kDurationS));
      // Whole rotations start 100 ms apart: the motor's speed, within its 0.1 % regulation.
      if (i > 1 && i + 1 < st.size()) {
        EXPECT_NEAR(static_cast<double>(st[i] - st[i - 1]), 100'000.0, 150.0);
      }
    }
    EXPECT_EQ(reader.stats().lidars[l].lost_packets, 0u);
  }
  EXPECT_EQ(s.captures, summary_.captures);
}

TEST_F(BundleSensorReaderTest, TruncatedStreamsReadToTheirEnd) {
  const std::string dir = copy_bundle("truncated");
  for (const char* f : {bundle::kLidarPcap, bundle::kImuXbus, bundle::kCanLog}) {
    const std::string p = dir + "/" + f;
    fs::resize_file(p, fs::file_size(p) / 2 + 7);  // mid-record
  }
  BundleSensorReader reader(dir);
  const ReadSummary s = read_all(reader, nullptr);
  EXPECT_EQ(s.host_order_violations, 0u);
  EXPECT_EQ(s.imu_not_monotonic, 0u);
  EXPECT_GT(s.imu, 500u);
  for (std::size_t l = 0; l < 2; ++l) EXPECT_GT(s.scans_per_lidar[l], 50u);
}

// can.log places every IMU sample and lidar stamp on the TST timeline: without it there is
// nothing to read. Without imu.xbus the walk is still there (issue 10, "a bundle without IMU"):
// the lidars are read, no IMU sample comes, and the reader says why.
TEST_F(BundleSensorReaderTest, MissingCanStreamIsAClearErrorMissingImuIsAWarning) {
  const std::string no_can = copy_bundle(std::string("missing-") + bundle::kCanLog);
  fs::remove(no_can + "/" + bundle::kCanLog);
  try {
    BundleSensorReader reader(no_can);
    ADD_FAILURE() << "no error for a bundle without " << bundle::kCanLog;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bundle::kCanLog), std::string::npos) << e.what();
  }
  const std::string no_imu = copy_bundle(std::string("missing-") + bundle::kImuXbus);
  fs::remove(no_imu + "/" + bundle::kImuXbus);
  BundleSensorReader reader(no_imu);
  bool warned = false;
  for (const std::string& w : reader.warnings()) warned |= w.find("imu.xbus is missing") != std::string::npos;
  EXPECT_TRUE(warned);
  const ReadSummary s = read_all(reader, nullptr);
  EXPECT_EQ(s.imu, 0u);
  for (std::size_t l = 0; l < 2; ++l) EXPECT_GT(s.scans_per_lidar[l], 50u);
}

// The time server's pulse frames lost for 3 s (a CAN stretch the host did not receive): the IMU
// answered them all, the bundle reader pairs those answers by PacketCounter, and their pulse TST
// comes from the sequence, so the stamps stay as good as before.
TEST_F(BundleSensorReaderTest, LostPulseStretchIsBridgedBySequence) {
  const std::string dir = copy_bundle("lost-pulses");
  const std::string can = dir + "/" + bundle::kCanLog;
  std::ifstream in(can);
  std::string line, kept;
  std::uint64_t dropped = 0;
  std::uint64_t pulse_index = 0;
  while (std::getline(in, line)) {
    const bool pulse = line.find(" 081#") != std::string::npos;
    if (pulse && pulse_index++ >= 800 && pulse_index <= 1100) {
      ++dropped;
      continue;
    }
    kept += line + "\n";
  }
  in.close();
  ASSERT_GT(dropped, 250u);
  std::ofstream(can, std::ios::trunc) << kept;
  const ImuTruth truth = imu_truth(options_, summary_);
  BundleSensorReader reader(dir);
  const ReadSummary s = read_all(reader, &truth);
  EXPECT_GE(reader.stats().imu.pulse_by_sequence, dropped);
  EXPECT_EQ(s.imu_stf_mismatch, 0u);
  EXPECT_EQ(s.imu_outside_bound, 0u);
  EXPECT_EQ(s.imu_not_monotonic, 0u);
  EXPECT_EQ(reader.stats().imu_clock.resets, 0u);
  EXPECT_GT(s.imu, summary_.imu_messages - summary_.imu_repeats - 120);
}

TEST_F(BundleSensorReaderTest, ImuVectorsAreRotatedIntoTheBase) {
  // A rig whose IMU is mounted yawed 90 deg: the base-frame gyro is the IMU's rotated by it.
  const std::string dir = copy_bundle("rotated-imu");
  const std::string rig_text = [] {
    std::ifstream f(config::default_rig_path());
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }();
  const auto pos = rig_text.find("T_base_imu:");
  ASSERT_NE(pos, std::string::npos);
  std::string rotated = rig_text;
  const auto rpy = rotated.find("rpy_deg: [0.0, 0.0, 0.0]", pos);
  ASSERT_NE(rpy, std::string::npos);
  rotated.replace(rpy, std::string("rpy_deg: [0.0, 0.0, 0.0]").size(), "rpy_deg: [0.0, 0.0, 90.0]");
  const std::string rig_path = dir + "/rotated_rig.yaml";
  std::ofstream(rig_path) << rotated;
  BundleInputOptions opt;
  opt.rig_path = rig_path;
  BundleSensorReader plain(options_.out_dir), turned(dir, opt);
  SensorEvent a, b;
  int compared = 0;
  while (compared < 200) {
    bool got_a = false, got_b = false;
    while (!got_a && plain.next(a)) got_a = a.kind == SensorEvent::Kind::kImu;
    while (!got_b && turned.next(b)) got_b = b.kind == SensorEvent::Kind::kImu;
    ASSERT_TRUE(got_a && got_b);
    // Rz(90): (x, y, z) -> (-y, x, z).
    EXPECT_NEAR(b.imu.gyro_rad_s.x(), -a.imu.gyro_rad_s.y(), 1e-9);
    EXPECT_NEAR(b.imu.gyro_rad_s.y(), a.imu.gyro_rad_s.x(), 1e-9);
    EXPECT_NEAR(b.imu.accel_m_s2.z(), a.imu.accel_m_s2.z(), 1e-9);
    ++compared;
  }
}

}  // namespace
}  // namespace armap::bundle_input
