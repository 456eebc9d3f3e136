#include "odometry_run.hpp"

#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "armap/bundle_input/sensor_input.hpp"
#include "armap/io/pcd.hpp"
#include "armap/odometry/odometry_front_end.hpp"
#include "odometry_folder.hpp"

namespace armap::global_opt::bench {
namespace fs = std::filesystem;

namespace {

void correct_tilted(Scan& scan, const Pose3d& correction, std::size_t tilted) {
  const Eigen::Matrix3f r = correction.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = correction.translation().cast<float>();
  for (LidarPoint& q : scan.points) {
    if (q.lidar_id != tilted) continue;
    const Eigen::Vector3f p = r * Eigen::Vector3f(q.x, q.y, q.z) + t;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
  }
}

}  // namespace

MountState read_odometry_dir(const std::string& dir, const SweepSink& sink, std::size_t tilted_lidar_id) {
  MountState mount;
  {
    std::ifstream in(dir + "/summary.json");
    if (!in) throw std::runtime_error(dir + "/summary.json: cannot open");
    const nlohmann::json s = nlohmann::json::parse(in);
    const auto& m = s.at("mount_calibration");
    mount.state = m.value("state", "");
    if (mount.state == "calibrated") {
      const auto t = m.at("translation_mm");
      const auto r = m.at("rpy_deg");
      constexpr double kRad = std::numbers::pi / 180.0;
      mount.correction = Pose3d::from_xyz_rpy(
          {t[0].get<double>() * 1e-3, t[1].get<double>() * 1e-3, t[2].get<double>() * 1e-3},
          r[0].get<double>() * kRad, r[1].get<double>() * kRad, r[2].get<double>() * kRad);
    }
  }
  // The sweep flagged mount_calibrated decided it after its own de-skew: it and the earlier ones
  // carry the nominal mount.
  std::size_t nominal_until = 0;
  bool any_nominal = false;
  if (mount.state == "calibrated") {
    std::ifstream in(dir + "/sweeps.jsonl");
    if (!in) throw std::runtime_error(dir + "/sweeps.jsonl: cannot open");
    std::string line;
    while (!any_nominal && std::getline(in, line)) {
      const nlohmann::json j = nlohmann::json::parse(line);
      for (const auto& f : j.at("flags")) {
        if (f == "mount_calibrated") {
          nominal_until = j.at("sweep").get<std::size_t>();
          any_nominal = true;
        }
      }
    }
    if (!any_nominal) throw std::runtime_error(dir + ": summary says calibrated but no sweep is flagged mount_calibrated");
  }
  const std::size_t read = armap::bench::for_each_odometry_scan(dir, [&](const armap::bench::OdometryFolderScan& f) {
    const io::PointCloud& cloud = *f.cloud;
    const std::size_t n = f.index;
    if (cloud.ring.size() != cloud.points.size()) {
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.pcd", n);
      throw std::runtime_error((fs::path(dir) / "scans" / name).string() + ": no ring field");
    }
    OdometrySweep s;
    s.index = n;
    s.stamp_tst_us = f.stamp_tst_us;
    s.T_map_base = f.T_map_base;
    s.points.frame = ScanFrame::kBase;
    s.points.stamp_tst_us = s.stamp_tst_us;
    s.points.points.reserve(cloud.points.size());
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      LidarPoint q;
      q.x = cloud.points[i].x();
      q.y = cloud.points[i].y();
      q.z = cloud.points[i].z();
      q.lidar_id = static_cast<std::uint8_t>(cloud.ring[i] / 16);
      q.ring = static_cast<std::uint16_t>(cloud.ring[i] % 16);
      s.points.points.push_back(q);
    }
    if (any_nominal && n <= nominal_until) correct_tilted(s.points, mount.correction, tilted_lidar_id);
    sink(s);
  });
  if (read == 0) throw std::runtime_error(dir + "/scans: no sweep");
  return mount;
}

MountState run_odometry(const std::string& bundle, bool mount_calibration, const SweepSink& sink,
                        std::size_t tilted_lidar_id) {
  const auto t0 = std::chrono::steady_clock::now();
  bundle_input::SensorInput reader(bundle, {});
  odometry::OdometryParams params;
  params.mount_calibration.enabled = mount_calibration;
  odometry::OdometryFrontEnd front(reader.rig(), params);
  odometry::OdometryResult result;
  // Sweeps wait here while the mount is being calibrated (at most its 40 s deadline, ~400 sweeps):
  // only its decision says how to move their tilted-lidar points.
  std::deque<OdometrySweep> waiting;
  std::size_t index = 0;
  MountState mount;
  const auto drain = [&] {
    while (front.poll(result)) {
      OdometrySweep s;
      s.index = index++;
      s.stamp_tst_us = result.stamp_tst_us;
      s.T_map_base = result.T_map_base;
      s.points = std::move(result.deskewed);
      s.points.frame = ScanFrame::kBase;
      const auto& m = front.odometry().mount_calibration();
      if (m.state == odometry::MountCalibrationState::kCollecting) {
        waiting.push_back(std::move(s));
        continue;
      }
      if (!waiting.empty() || (result.flags & odometry::kFlagMountCalibrated) != 0) {
        waiting.push_back(std::move(s));  // the deciding sweep was de-skewed before the decision
        for (OdometrySweep& w : waiting) {
          if (m.state == odometry::MountCalibrationState::kCalibrated) correct_tilted(w.points, m.correction, tilted_lidar_id);
          sink(w);
        }
        waiting.clear();
        continue;
      }
      sink(s);
    }
  };
  bundle_input::SensorEvent event;
  while (reader.next(event)) {
    if (event.kind == bundle_input::SensorEvent::Kind::kScan) {
      front.add_scan(std::move(event.scan));
    } else if (event.kind == bundle_input::SensorEvent::Kind::kImu) {
      front.add_imu(event.imu);
    }
    drain();
  }
  front.finish();  // the last poll ends the input, which decides a calibration still collecting
  drain();
  const auto& m = front.odometry().mount_calibration();
  for (OdometrySweep& w : waiting) {
    if (m.state == odometry::MountCalibrationState::kCalibrated) correct_tilted(w.points, m.correction, tilted_lidar_id);
    sink(w);
  }
  mount.state = odometry::to_string(m.state);
  if (m.state == odometry::MountCalibrationState::kCalibrated) mount.correction = m.correction;
  mount.odometry_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return mount;
}

}  // namespace armap::global_opt::bench
