#include "odometry_run.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "armap/eval/trajectory.hpp"
#include "armap/io/pcd.hpp"

namespace armap::global_opt::bench {
namespace fs = std::filesystem;

OdometryRun read_odometry_run(const std::string& dir, std::size_t tilted_lidar_id) {
  OdometryRun run;
  const auto poses = eval::load_tum_trajectory(dir + "/trajectory.tum");
  {
    std::ifstream in(dir + "/summary.json");
    if (!in) throw std::runtime_error(dir + "/summary.json: cannot open");
    const nlohmann::json s = nlohmann::json::parse(in);
    if (s.contains("mount_calibration")) {
      const auto& m = s["mount_calibration"];
      run.mount_state = m.value("state", "");
      const auto t = m["translation_mm"];
      const auto r = m["rpy_deg"];
      constexpr double kRad = std::numbers::pi / 180.0;
      if (run.mount_state == "calibrated") {
        run.calibrated = true;
        run.mount_correction = Pose3d::from_xyz_rpy({t[0].get<double>() * 1e-3, t[1].get<double>() * 1e-3,
                                                     t[2].get<double>() * 1e-3},
                                                    r[0].get<double>() * kRad, r[1].get<double>() * kRad,
                                                    r[2].get<double>() * kRad);
      }
    }
  }
  if (run.calibrated) {
    // The sweep flagged mount_calibrated decided it, after its own de-skew: it and the earlier ones
    // carry the nominal mount.
    std::ifstream in(dir + "/sweeps.jsonl");
    if (!in) throw std::runtime_error(dir + "/sweeps.jsonl: cannot open");
    std::string line;
    bool found = false;
    while (std::getline(in, line)) {
      const nlohmann::json j = nlohmann::json::parse(line);
      for (const auto& f : j["flags"]) {
        if (f == "mount_calibrated") {
          run.calibrated_after = j["sweep"].get<std::size_t>();
          found = true;
        }
      }
      if (found) break;
    }
    if (!found) throw std::runtime_error(dir + ": summary says calibrated but no sweep is flagged mount_calibrated");
  }
  const Eigen::Matrix3f cr = run.mount_correction.rotation_matrix().cast<float>();
  const Eigen::Vector3f ct = run.mount_correction.translation().cast<float>();
  for (std::size_t n = 0; n < poses.size(); ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.pcd", n);
    const fs::path pcd = fs::path(dir) / "scans" / name;
    if (!fs::exists(pcd)) continue;
    const io::PointCloud cloud = io::read_pcd(pcd.string());
    if (cloud.ring.size() != cloud.points.size()) throw std::runtime_error(pcd.string() + ": no ring field");
    OdometrySweep s;
    s.index = n;
    s.stamp_tst_us = seconds_to_tst(poses[n].t_s);
    s.T_map_base = poses[n].pose;
    s.points.frame = ScanFrame::kBase;
    s.points.stamp_tst_us = s.stamp_tst_us;
    s.points.points.reserve(cloud.points.size());
    const bool nominal = run.calibrated && n <= run.calibrated_after;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      LidarPoint q;
      Eigen::Vector3f p = cloud.points[i];
      q.lidar_id = static_cast<std::uint8_t>(cloud.ring[i] / 16);
      q.ring = static_cast<std::uint16_t>(cloud.ring[i] % 16);
      if (nominal && q.lidar_id == tilted_lidar_id) p = cr * p + ct;
      q.x = p.x();
      q.y = p.y();
      q.z = p.z();
      s.points.points.push_back(q);
    }
    run.sweeps.push_back(std::move(s));
  }
  if (run.sweeps.empty()) throw std::runtime_error(dir + "/scans: no sweep");
  return run;
}

}  // namespace armap::global_opt::bench
