// The odometry on the real RS-16 capture ARMAP_SHARED_DATA/rs16-washing-house (4 s, 40 rotations,
// small indoor room, no IMU, no ground truth; skipped when absent): read with PcapScanReader as
// the rig's lidar_h on the capture's ports 2244/7788, run by OdometryFrontEnd without the IMU.
// Without ground truth, tracking is judged by what a correct estimate must show: every sweep
// registered (none lost), finite poses, motion within what the scene allows, and a map as sharp
// as the scans it is made of. Bounds and the measurements behind them: docs/real-data-odometry.md.
//
// ARMAP_WASHING_HOUSE_OUT=DIR keeps the run (trajectory.tum, sweeps.jsonl, scans/) for
// `armap-eval sharpness DIR` and the top-view plot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/bundle_input/pcap_scan_reader.hpp"
#include "armap/eval/map_sharpness.hpp"
#include "armap/odometry/odometry_front_end.hpp"
#include "armap/odometry/odometry_output.hpp"

namespace armap::bundle_input {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 57.29577951308232;

std::string washing_house_pcap() {
  const char* root = std::getenv("ARMAP_SHARED_DATA");
  if (root == nullptr) return {};
  const fs::path p = fs::path(root) / "rs16-washing-house" / "rs16_washing_house.pcap";
  return fs::is_regular_file(p) ? p.string() : std::string();
}

std::string rig_path() {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  return (fs::path(src != nullptr ? src : ".") / "firmware_config" / "rig.yaml").string();
}

struct OdomRun {
  std::vector<odometry::OdometryResult> results;
  std::size_t scans_read = 0;
};

OdomRun run_odometry(const std::string& pcap, const std::string& keep_dir) {
  const config::RigConfig rig = config::load_rig_config(rig_path());
  PcapScanOptions po;
  po.lidar_index = 0;  // lidar_h
  po.overrides.msop_port = 2244;
  po.overrides.difop_port = 7788;
  PcapScanReader reader(pcap, rig, po);
  odometry::OdometryParams params;
  params.use_imu = false;
  params.lidar_mask = 1;
  odometry::OdometryFrontEnd front(reader.rig(), params);
  std::unique_ptr<odometry::OdometryOutputWriter> writer;
  if (!keep_dir.empty()) writer = std::make_unique<odometry::OdometryOutputWriter>(keep_dir);
  OdomRun run;
  SensorEvent e;
  odometry::OdometryResult r;
  const auto drain = [&] {
    while (front.poll(r)) {
      if (writer) writer->write(r);
      run.results.push_back(r);
    }
  };
  while (reader.next(e)) {
    ++run.scans_read;
    front.add_scan(std::move(e.scan));
    drain();
  }
  front.finish();
  drain();
  if (writer) writer->finish({});  // trajectory.tum, map.ply, summary.json
  return run;
}

std::vector<Eigen::Vector3f> map_points(const odometry::OdometryResult& r, const Pose3d& T_map_base) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(r.deskewed.points.size());
  const Eigen::Matrix3d R = T_map_base.rotation().toRotationMatrix();
  const Eigen::Vector3d t = T_map_base.translation();
  for (const LidarPoint& p : r.deskewed.points) {
    out.push_back((R * Eigen::Vector3d(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)) + t)
                      .cast<float>());
  }
  return out;
}

TEST(WashingHouseOdometry, TracksTheRealRs16CaptureWithoutImu) {
  const std::string pcap = washing_house_pcap();
  if (pcap.empty()) GTEST_SKIP() << "rs16-washing-house capture not present under ARMAP_SHARED_DATA";
  const char* keep = std::getenv("ARMAP_WASHING_HOUSE_OUT");
  const OdomRun run = run_odometry(pcap, keep != nullptr ? keep : "");
  ASSERT_GE(run.scans_read, 39u);
  // Every rotation except a partial first or last one makes a sweep.
  ASSERT_GE(run.results.size(), run.scans_read - 1);

  std::size_t lost = 0, degraded = 0, tracking = 0, partial = 0;
  double max_offset_m = 0, path_m = 0, max_angle_deg = 0;
  const Pose3d first = run.results.front().T_map_base;
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    const odometry::OdometryResult& r = run.results[i];
    const Pose3d& T = r.T_map_base;
    ASSERT_TRUE(pose_finite(T)) << "sweep " << i;
    lost += r.health == odometry::Health::kLost;
    degraded += r.health == odometry::Health::kDegraded;
    tracking += r.health == odometry::Health::kTracking;
    const Pose3d rel = first.inverse() * T;
    max_offset_m = std::max(max_offset_m, rel.translation().norm());
    max_angle_deg = std::max(max_angle_deg, Eigen::AngleAxisd(rel.rotation()).angle() * kRadToDeg);
    if (i > 0) path_m += (T.translation() - run.results[i - 1].T_map_base.translation()).norm();
    if ((r.flags & odometry::kFlagIncompleteScan) != 0) {
      // The capture starts and ends mid-rotation: at most those two sweeps are partial, and flagged.
      ++partial;
      continue;
    }
    // A whole rotation: registered, and nothing wrong with it but the missing IMU.
    EXPECT_NE(r.health, odometry::Health::kLost) << "sweep " << i << " " << odometry::describe_flags(r.flags);
    EXPECT_EQ(r.flags & ~odometry::kFlagNoImu, 0u) << "sweep " << i << " " << odometry::describe_flags(r.flags);
  }
  std::printf("sweeps %zu (%zu partial): tracking %zu, degraded %zu, lost %zu\n", run.results.size(), partial, tracking,
              degraded, lost);
  std::printf("max offset from the first pose %.4f m, path %.4f m, max rotation %.3f deg\n", max_offset_m, path_m,
              max_angle_deg);
  EXPECT_LE(partial, 2u);
  // The sensor stood still (docs/real-data-odometry.md: the map built with identity poses is as
  // sharp as the estimated one); measured 1.2 cm / 0.15 deg of estimate wander. 5 cm and 1 deg
  // are 4x and 7x that, and a fifth of the smallest motion a walk would show in 4 s.
  EXPECT_LT(max_offset_m, 0.05);
  EXPECT_LT(max_angle_deg, 1.0);

  // Sharpness of the whole-rotation sweeps' map: as estimated, with identity poses, and with every
  // other sweep moved 2 cm (what a registration error of that size would do to it).
  std::vector<Eigen::Vector3f> all, still, shaken;
  for (std::size_t i = 0; i < run.results.size(); ++i) {
    const auto& r = run.results[i];
    if ((r.flags & odometry::kFlagIncompleteScan) != 0) continue;
    const auto pts = map_points(r, r.T_map_base);
    all.insert(all.end(), pts.begin(), pts.end());
    const auto id = map_points(r, Pose3d::identity());
    still.insert(still.end(), id.begin(), id.end());
    const Pose3d off(Eigen::Quaterniond::Identity(), Eigen::Vector3d(i % 2 == 0 ? 0.02 : 0.0, 0.0, 0.0));
    const auto sh = map_points(r, off * r.T_map_base);
    shaken.insert(shaken.end(), sh.begin(), sh.end());
  }
  const auto& mid = run.results[run.results.size() / 2];
  const auto single = map_points(mid, mid.T_map_base);
  const eval::SharpnessResult map_s = eval::map_sharpness(all);
  const eval::SharpnessResult scan_s = eval::map_sharpness(single);
  const eval::SharpnessResult still_s = eval::map_sharpness(still);
  const eval::SharpnessResult shaken_s = eval::map_sharpness(shaken);
  const auto row = [](const char* what, const eval::SharpnessResult& s) {
    std::printf("  %-26s mean %.4f median %.4f p90 %.4f m (%zu planes of %zu queries, %zu points)\n", what, s.mean_m,
                s.median_m, s.p90_m, s.planes, s.queries, s.points);
  };
  std::printf("sharpness (radius 0.15 m):\n");
  row("map, estimated poses", map_s);
  row("single scan", scan_s);
  row("map, identity poses", still_s);
  row("map, 2 cm on every other", shaken_s);
  ASSERT_GT(scan_s.planes, 1000u);
  ASSERT_GT(map_s.planes, 10'000u);
  // Measured (docs/real-data-odometry.md): median 1.05x the single scan's, identity poses the same;
  // 2 cm on every other sweep makes it 1.42x. The mean is dominated by the non-planar tail (p90 3 cm:
  // clutter, corners) and moves less (1.13x estimated, 1.25x shaken). 1.2x on the median lies
  // between the estimate and a 2 cm error; 1.5x on the mean is the brief's loose "< 2x" made tighter.
  EXPECT_LT(map_s.median_m, 1.2 * scan_s.median_m);
  EXPECT_LT(map_s.mean_m, 1.5 * scan_s.mean_m);
}

}  // namespace
}  // namespace armap::bundle_input
