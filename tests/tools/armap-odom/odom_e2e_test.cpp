// armap-odom as a user runs it, on simulated bundles with ground truth: accuracy on a clean walk,
// and the bad inputs of the odometry issue (IMU stream ending, a lidar dropping out, half of a
// stretch's packets lost, a minute standing still, a person walking right in front, no lidar
// data at all). Each bad bundle is the clean one changed in one way, so what breaks is known.
//
// The accuracy bounds are the (ATE RMSE < 0.03 m indoors); the looser bounds of the
// degraded runs are stated next to each case. The full figures on three scenes and three seeds
// are produced by scripts/odom-accuracy.sh and listed in docs/odometry.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/eval/association.hpp"
#include "armap/eval/ate.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/io/tum.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"
#include "odom_run.hpp"

namespace {

namespace fs = std::filesystem;
using armap::test::CommandResult;
using armap::test::run_command;

fs::path work_dir() { return armap::test::odom_work_dir(); }

std::string source_dir() {
  const char* s = std::getenv("ARMAP_SOURCE_DIR");
  return s != nullptr ? s : ".";
}

fs::path simulate(const std::string& name, const std::string& scene, int seed, double duration_s) {
  return armap::test::simulate_bundle(name, scene, seed, duration_s);
}

fs::path clean_office() { return simulate("office", "office", 21, 40.0); }

fs::path copy_bundle(const fs::path& from, const std::string& name) {
  const fs::path to = work_dir() / name;
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

using armap::test::count_flag;
using armap::test::count_health;
using armap::test::OdomRun;

OdomRun odom(const fs::path& bundle, const std::string& name, const std::string& options = "--no-scans") {
  return armap::test::run_odom(bundle, name, options);
}

// Rewrites lidar.pcap keeping the frames `keep` accepts (UDP destination port, capture time).
template <typename Keep>
void filter_lidar_pcap(const fs::path& bundle, Keep keep) {
  const std::string path = (bundle / "lidar.pcap").string();
  const std::string tmp = path + ".new";
  {
    armap::io::PcapReader in(path);
    armap::io::PcapWriter out(tmp, in.linktype());
    armap::io::PcapRecord rec;
    armap::HostNs first_ns = -1;
    while (in.next(rec)) {
      if (first_ns < 0) first_ns = rec.host_ns;
      armap::io::UdpView udp;
      if (!armap::io::parse_udp_frame(rec.data, in.linktype(), udp, nullptr)) continue;
      if (keep(udp.dst.port, static_cast<double>(rec.host_ns - first_ns) * 1e-9)) out.write(rec.host_ns, rec.data);
    }
    out.close();
  }
  fs::rename(tmp, path);
}

void expect_all_poses_finite(const OdomRun& r) {
  for (const auto& p : armap::io::read_tum((r.out / "trajectory.tum").string())) {
    ASSERT_TRUE(p.pose.translation().allFinite()) << p.t_s;
  }
}

TEST(OdomE2e, CleanOfficeWalkIsWithinTheAccuracyBudget) {
  const OdomRun r = odom(clean_office(), "clean", "");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  // 40 s at 10 Hz: every primary rotation becomes a sweep (the first and last may be partial).
  EXPECT_GE(r.sweeps.size(), 395u);
  EXPECT_EQ(count_health(r, "lost"), 0);
  // The IMU's first sample arrives with the first pulse, after the first rotation began, and its
  // stream ends with the recording, before the last rotation does: only the sweeps of the first
  // and the last 0.3 s may lack it.
  const double t0 = r.sweeps.front()["t"].get<double>(), t1 = r.sweeps.back()["t"].get<double>();
  for (const auto& s : r.sweeps) {
    if (s["t"].get<double>() > t0 + 0.3 && s["t"].get<double>() < t1 - 0.3) {
      EXPECT_EQ(s["flags"].get<std::string>().find("no_imu"), std::string::npos) << s.dump();
    }
  }
  EXPECT_LT(r.ate.translation_m.rmse, 0.03) << r.command.output;
  EXPECT_GT(r.ate.pairs, 390u);
  expect_all_poses_finite(r);
  // De-skewed scans for the back end: one binary PCD per sweep.
  std::size_t pcds = 0;
  for (const auto& e : fs::directory_iterator(r.out / "scans")) pcds += e.path().extension() == ".pcd";
  EXPECT_EQ(pcds, r.sweeps.size());
  std::printf("clean office: ATE rmse %.4f m, max %.4f m over %zu poses\n", r.ate.translation_m.rmse,
              r.ate.translation_m.max, r.ate.pairs);
}

TEST(OdomE2e, SameBundleGivesTheSameTrajectoryByteForByte) {
  const OdomRun a = odom(clean_office(), "det_a");
  const OdomRun b = odom(clean_office(), "det_b");
  ASSERT_EQ(a.command.exit_code, 0) << a.command.output;
  ASSERT_EQ(b.command.exit_code, 0) << b.command.output;
  EXPECT_EQ(armap::test::read_file((a.out / "trajectory.tum").string()),
            armap::test::read_file((b.out / "trajectory.tum").string()));
}

TEST(OdomE2e, ImuStreamEndingMidwayDegradesButKeepsTracking) {
  const fs::path bundle = copy_bundle(clean_office(), "imu_cut");
  const fs::path imu = bundle / "imu.xbus";
  fs::resize_file(imu, fs::file_size(imu) / 2);  // the second half of the walk has no IMU
  const OdomRun r = odom(bundle, "imu_cut");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  const int no_imu = count_flag(r, "no_imu");
  // About half of the sweeps (the stream ends at ~20 s of 40 s), each one flagged and degraded.
  EXPECT_GT(no_imu, 150);
  EXPECT_LT(no_imu, 260);
  EXPECT_GE(count_health(r, "degraded"), no_imu);
  EXPECT_EQ(count_health(r, "lost"), 0);
  // Without the gyro the rotation prior is the last sweep's motion; indoors the map still holds
  // the pose: bound at the outdoor budget.
  EXPECT_LT(r.ate.translation_m.rmse, 0.06);
  expect_all_poses_finite(r);
}

TEST(OdomE2e, TiltedLidarDroppingOutIsFlaggedAndBridged) {
  const fs::path bundle = copy_bundle(clean_office(), "lidar_t_gone");
  // lidar_t (MSOP 6700, DIFOP 7789) silent from 12 s to 22 s of the recording.
  filter_lidar_pcap(bundle, [](std::uint16_t port, double t_s) {
    return !((port == 6700 || port == 7789) && t_s > 12.0 && t_s < 22.0);
  });
  const OdomRun r = odom(bundle, "lidar_t_gone");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  const int missing = count_flag(r, "lidar_missing");
  EXPECT_GT(missing, 90);  // ~100 sweeps of 10 s
  EXPECT_LT(missing, 115);
  EXPECT_EQ(count_health(r, "lost"), 0);
  EXPECT_LT(r.ate.translation_m.rmse, 0.04);
  expect_all_poses_finite(r);
}

TEST(OdomE2e, HalfThePacketsLostForTwoSecondsIsFlagged) {
  const fs::path bundle = copy_bundle(clean_office(), "half_lost");
  int n = 0;
  filter_lidar_pcap(bundle, [&n](std::uint16_t port, double t_s) {
    if (port != 6699 || t_s < 15.0 || t_s > 17.0) return true;
    return (n++ % 2) == 0;
  });
  const OdomRun r = odom(bundle, "half_lost");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_GE(count_flag(r, "incomplete_scan"), 18);
  EXPECT_EQ(count_health(r, "lost"), 0);
  EXPECT_LT(r.ate.translation_m.rmse, 0.03);
  expect_all_poses_finite(r);
}

// The office scene with one change to its text; fails the test if the anchor is not there.
fs::path office_variant(const std::string& name, const std::string& anchor, const std::string& replacement) {
  std::string text = armap::test::read_text(source_dir() + "/sim/scenes/office.yaml");
  const auto at = text.find(anchor);
  EXPECT_NE(at, std::string::npos) << "office.yaml no longer has: " << anchor;
  if (at != std::string::npos) text.replace(at, anchor.size(), replacement);
  const fs::path path = work_dir() / (name + ".yaml");
  armap::test::write_text(path.string(), text);
  return path;
}

TEST(OdomE2e, StandingStillForAMinuteNeitherDriftsNorLosesTrack) {
  // The second stop of the route (after ~15 m of walking) held for 60 s instead of 3 s.
  const fs::path scene = office_variant("long_stop", "{xy: [5.25, 11.5], stop_s: 3}", "{xy: [5.25, 11.5], stop_s: 60}");
  const fs::path bundle = simulate("long_stop", scene.string(), 22, 85.0);
  const OdomRun r = odom(bundle, "long_stop");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_EQ(count_health(r, "lost"), 0);
  EXPECT_LT(r.ate.translation_m.rmse, 0.03);
  // While standing, the estimate must stay put: the longest run of sweeps flagged standing_still.
  const auto poses = armap::io::read_tum((r.out / "trajectory.tum").string());
  ASSERT_EQ(poses.size(), r.sweeps.size());
  std::size_t best_begin = 0, best_len = 0;
  for (std::size_t i = 0; i < poses.size();) {
    std::size_t j = i;
    while (j < poses.size() && r.sweeps[j]["flags"].get<std::string>().find("standing_still") != std::string::npos) ++j;
    if (j - i > best_len) {
      best_begin = i;
      best_len = j - i;
    }
    i = j + 1;
  }
  // Most of the 600 sweeps of the stop (the detector needs whole still windows).
  EXPECT_GT(best_len, 500u);
  // Compared with how much the operator really moved meanwhile (body sway of the gait model):
  // the estimate may spread at most 1 cm more than the truth, in every axis.
  std::vector<armap::eval::StampedPose> est_stop;
  for (std::size_t i = best_begin; i < best_begin + best_len; ++i) est_stop.push_back({poses[i].t_s, poses[i].pose});
  const auto ref = armap::eval::load_tum_trajectory((bundle / "ground_truth/trajectory.tum").string());
  const auto stop_pairs = armap::eval::associate(est_stop, ref);
  ASSERT_EQ(stop_pairs.size(), est_stop.size());
  Eigen::Vector3d est_lo = Eigen::Vector3d::Constant(1e9), est_hi = -est_lo, ref_lo = est_lo, ref_hi = est_hi;
  for (const auto& p : stop_pairs) {
    est_lo = est_lo.cwiseMin(p.est.translation());
    est_hi = est_hi.cwiseMax(p.est.translation());
    ref_lo = ref_lo.cwiseMin(p.ref.translation());
    ref_hi = ref_hi.cwiseMax(p.ref.translation());
  }
  const Eigen::Vector3d est_spread = est_hi - est_lo, ref_spread = ref_hi - ref_lo;
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(est_spread[axis], ref_spread[axis] + 0.01) << axis;
  std::printf("standing %zu sweeps: estimate spread %.4f %.4f %.4f m, truth %.4f %.4f %.4f m\n", best_len,
              est_spread.x(), est_spread.y(), est_spread.z(), ref_spread.x(), ref_spread.y(), ref_spread.z());
  expect_all_poses_finite(r);
}

TEST(OdomE2e, PersonWalkingRightInFrontDoesNotPullThePose) {
  // Someone walking 1-2 m ahead of the operator along the first corridor, at the same speed.
  const fs::path scene =
      office_variant("person_ahead", "people:\n",
                     "people:\n  - {id: walker_ahead, radius_m: 0.25, height_m: 1.80, speed_m_s: 1.2, start_delay_s: 3,"
                     " path: [[18.6, 7.75], [5.25, 7.75]]}\n");
  const fs::path bundle = simulate("person_ahead", scene.string(), 23, 30.0);
  const OdomRun r = odom(bundle, "person_ahead");
  ASSERT_EQ(r.command.exit_code, 0) << r.command.output;
  EXPECT_EQ(count_health(r, "lost"), 0);
  EXPECT_EQ(count_flag(r, "jump"), 0);
  EXPECT_LT(r.ate.translation_m.rmse, 0.03);
}

TEST(OdomE2e, BundleWithoutLidarDataExitsWithAClearMessage) {
  const fs::path bundle = copy_bundle(clean_office(), "no_lidar");
  filter_lidar_pcap(bundle, [](std::uint16_t, double) { return false; });
  const OdomRun r = odom(bundle, "no_lidar");
  EXPECT_EQ(r.command.exit_code, 1) << r.command.output;  // bad input data, not a usage error
  EXPECT_NE(r.command.output.find("0 sweeps"), std::string::npos) << r.command.output;
}

TEST(OdomE2e, MissingBundleIsAnError) {
  const OdomRun r = odom(work_dir() / "does_not_exist", "missing");
  EXPECT_EQ(r.command.exit_code, 1) << r.command.output;
  EXPECT_NE(r.command.output.find("does_not_exist"), std::string::npos) << r.command.output;
}

}  // namespace
