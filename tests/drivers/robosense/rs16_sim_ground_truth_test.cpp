// End to end on simulated data: armap-sim writes an office bundle (6 s: the operator stands for
// ~3.5 s, then walks); Rs16Stream decodes both lidars from it; every point is moved into the map
// with the TRUE pose at its own TST (ground_truth/trajectory.tum, interpolated) and the TRUE mounting
// (ground_truth/extrinsics.yaml), and must lie on the true surfaces (ground_truth/map.ply, sampled
// at 5 cm with normals): point-to-plane distance to the nearest map sample, found by a voxel hash.
// A control decodes the same points as if all were fired at the scan stamp: while walking that
// must be measurably worse, which shows the check sees per-point time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <unordered_map>

#include <unistd.h>

#include "armap/config/rig_config.hpp"
#include "armap/bundle_input/lidar_datagram_router.hpp"
#include "armap/bundle_input/lidar_recording.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"

namespace armap::robosense {
namespace {

namespace fs = std::filesystem;

class VoxelHash {
 public:
  VoxelHash(const io::PointCloud& map, double cell_m) : map_(map), cell_(cell_m) {
    for (std::size_t i = 0; i < map.points.size(); ++i) cells_[key(map.points[i].cast<double>())].push_back(i);
  }
  // Nearest map sample within one cell of p: its index, or -1.
  long nearest(const Eigen::Vector3d& p) const {
    const auto c = coords(p);
    long best = -1;
    double best_d2 = cell_ * cell_;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells_.end()) continue;
          for (std::size_t i : it->second) {
            const double d2 = (map_.points[i].cast<double>() - p).squaredNorm();
            if (d2 < best_d2) {
              best_d2 = d2;
              best = static_cast<long>(i);
            }
          }
        }
    return best;
  }

 private:
  std::array<std::int64_t, 3> coords(const Eigen::Vector3d& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell_)), static_cast<std::int64_t>(std::floor(p.y() / cell_)),
            static_cast<std::int64_t>(std::floor(p.z() / cell_))};
  }
  static std::int64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
    return ((x & 0x1FFFFF) << 42) | ((y & 0x1FFFFF) << 21) | (z & 0x1FFFFF);
  }
  std::int64_t key(const Eigen::Vector3d& p) const {
    const auto c = coords(p);
    return pack(c[0], c[1], c[2]);
  }
  const io::PointCloud& map_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

Pose3d pose_at(const std::vector<io::TumPose>& traj, double t_s) {
  const auto it =
      std::lower_bound(traj.begin(), traj.end(), t_s, [](const io::TumPose& p, double t) { return p.t_s < t; });
  if (it == traj.begin()) return traj.front().pose;
  if (it == traj.end()) return traj.back().pose;
  const io::TumPose& b = *it;
  const io::TumPose& a = *(it - 1);
  return interpolate(a.pose, b.pose, (t_s - a.t_s) / (b.t_s - a.t_s));
}

struct Residuals {
  // point-to-plane, m (1 m = no map sample within 10 cm)
  std::vector<double> per_point, per_point_walking, at_stamp;
  static double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
};

class Rs16SimGroundTruth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* bin = std::getenv("ARMAP_BINARY_DIR");
    const std::string sim = std::string(bin ? bin : "") + "/tools/armap-sim";
    if (!bin || !fs::exists(sim)) return;
    dir_ = new std::string((fs::temp_directory_path() / ("armap_rs16_gt_" + std::to_string(::getpid()))).string());
    fs::remove_all(*dir_);
    const std::string cmd =
        sim + " --scene office --seed 3 --duration 6 --map-spacing 0.05 --quiet --out " + *dir_ + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() {
    if (dir_) fs::remove_all(*dir_);
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    if (!dir_) GTEST_SKIP() << "armap-sim not built (ARMAP_BINARY_DIR/tools/armap-sim)";
  }

  Residuals check_lidar(int lidar_index) {
    const bundle_input::LidarRecording recording = bundle_input::open_lidar_recording(*dir_, "");
    const auto match = bundle_input::LidarMatch::kSenderAndPort;
    net::PcapSource source(recording.pcap_path, bundle_input::lidar_pcap_options(recording.rig, match, lidar_index));
    bundle_input::LidarDatagramRouter router(recording.rig, source.bindings());
    Rs16Stream& stream = router.stream(static_cast<std::size_t>(lidar_index));
    std::vector<Scan> scans;
    Scan scan;
    net::DatagramBatch batch;
    while (source.next(batch)) {
      for (const net::Datagram& d : batch) {
        const bundle_input::RoutedDatagram r = router.route(d);
        EXPECT_EQ(r.lidar, lidar_index);
        if (r.role == net::PortRole::kMsop) {
          EXPECT_TRUE(r.msop.ok() || r.msop.status == MsopStatus::kWaitingForDifop) << describe(r.msop);
        } else {
          EXPECT_TRUE(r.difop.ok());
        }
        while (stream.take_scan(scan)) scans.push_back(scan);
      }
    }
    router.finish();
    while (stream.take_scan(scan)) scans.push_back(scan);
    // The simulator feeds both lidars PPS + GPRMC from the time server (rig.md).
    EXPECT_EQ(stream.clock_status().state, LidarClockState::kSynced) << describe(stream.clock_status());
    EXPECT_EQ(stream.angle_source(), AngleSource::kDifop);
    EXPECT_EQ(stream.counters().lost_packets, 0u);
    EXPECT_GE(stream.counters().scans_complete, 55u);  // 6 s at 10 Hz, minus the partial ends

    const std::vector<io::TumPose> traj = io::read_tum(*dir_ + "/ground_truth/trajectory.tum");
    const config::RigConfig truth = config::load_rig_config(*dir_ + "/ground_truth/extrinsics.yaml");
    const Pose3d T_base_lidar = truth.lidars.at(static_cast<std::size_t>(lidar_index)).T_base_lidar;
    if (!map_) {
      map_ = std::make_unique<io::PointCloud>(io::read_ply(*dir_ + "/ground_truth/map.ply"));
      EXPECT_EQ(map_->normals.size(), map_->points.size());
      hash_ = std::make_unique<VoxelHash>(*map_, 0.1);
    }
    auto residual = [&](const Eigen::Vector3d& p_lidar, double t_s) {
      const Eigen::Vector3d p = (pose_at(traj, t_s) * T_base_lidar) * p_lidar;
      const long i = hash_->nearest(p);
      if (i < 0) return 1.0;
      const auto ui = static_cast<std::size_t>(i);
      return std::abs(map_->normals[ui].cast<double>().dot(p - map_->points[ui].cast<double>()));
    };
    Residuals r;
    const double walk_start_s = traj.front().t_s + 4.0;  // the operator is walking by then
    std::size_t k = 0;
    for (const Scan& s : scans) {
      const double stamp_s = tst_to_seconds(s.stamp_tst_us);
      for (const LidarPoint& pt : s.points) {
        if (++k % 7) continue;  // every 7th point is plenty for a median
        const Eigen::Vector3d p = Eigen::Vector3f(pt.x, pt.y, pt.z).cast<double>();
        const double t_s = static_cast<double>(s.stamp_tst_us * 1000 + pt.dt_ns) * 1e-9;
        r.per_point.push_back(residual(p, t_s));
        if (stamp_s > walk_start_s) r.at_stamp.push_back(residual(p, stamp_s));
        if (stamp_s > walk_start_s) r.per_point_walking.push_back(r.per_point.back());
      }
    }
    return r;
  }

  static std::string* dir_;
  std::unique_ptr<io::PointCloud> map_;
  std::unique_ptr<VoxelHash> hash_;
};
std::string* Rs16SimGroundTruth::dir_ = nullptr;

TEST_F(Rs16SimGroundTruth, PointsLieOnTheTrueSurfaces) {
  for (int lidar : {0, 1}) {
    const Residuals r = check_lidar(lidar);
    ASSERT_GT(r.per_point.size(), 100000u);
    const double all = Residuals::median(r.per_point);
    const double walking = Residuals::median(r.per_point_walking);
    const double stamped = Residuals::median(r.at_stamp);
    std::printf(
        "lidar %d: %zu points, median point-to-plane %.2f mm (walking %.2f mm); all at the scan stamp %.2f mm\n", lidar,
        r.per_point.size(), all * 1e3, walking * 1e3, stamped * 1e3);
    // Requirement: median < 1.5 cm (the simulator's 1 cm range noise alone gives ~7 mm).
    EXPECT_LT(all, 0.015) << lidar;
    EXPECT_LT(walking, 0.015) << lidar;
    // Ignoring per-point time while walking at ~1.2 m/s smears each rotation by up to 12 cm
    // (measured: 8.2 / 7.7 mm against 4.0 / 4.2 mm with per-point time, seed 3).
    EXPECT_GT(stamped, 1.5 * walking) << lidar;
  }
}

}  // namespace
}  // namespace armap::robosense
