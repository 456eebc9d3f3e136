#include "armap/eval/odometry_map.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "armap/eval/trajectory.hpp"
#include "armap/io/pcd.hpp"

namespace armap::eval {
namespace {

namespace fs = std::filesystem;

// "000123.pcd" -> 123; false for any other name (editor backups, other tools' files).
bool scan_number(const std::string& name, std::size_t& out) {
  if (name.size() != 10 || name.compare(6, 4, ".pcd") != 0) return false;
  std::size_t v = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    if (name[i] < '0' || name[i] > '9') return false;
    v = v * 10 + static_cast<std::size_t>(name[i] - '0');
  }
  out = v;
  return true;
}

}  // namespace

OdometryMap load_odometry_map(const std::string& odom_dir, bool allow_partial) {
  const fs::path dir(odom_dir);
  const std::string tum = complete_trajectory_path((dir / "trajectory.tum").string(), allow_partial);
  const std::vector<StampedPose> poses = load_tum_trajectory(tum);
  const fs::path scans = dir / "scans";
  if (!fs::is_directory(scans)) throw EvalError(scans.string() + ": no such folder (run the odometry with scans kept)");
  std::vector<std::size_t> numbers;
  for (const fs::directory_entry& e : fs::directory_iterator(scans)) {
    std::size_t n = 0;
    if (e.is_regular_file() && scan_number(e.path().filename().string(), n)) numbers.push_back(n);
  }
  if (numbers.empty()) throw EvalError(scans.string() + ": no NNNNNN.pcd scan");
  std::sort(numbers.begin(), numbers.end());  // directory order is the file system's, not ours
  OdometryMap map;
  map.poses = poses.size();
  for (const std::size_t n : numbers) {
    if (n >= poses.size()) {
      throw EvalError(scans.string() + ": scan " + std::to_string(n) + " has no pose (trajectory.tum has " +
                      std::to_string(poses.size()) + ")");
    }
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.pcd", n);
    const io::PointCloud cloud = io::read_pcd((scans / name).string());
    const Eigen::Matrix3f R = poses[n].pose.rotation().toRotationMatrix().cast<float>();
    const Eigen::Vector3f t = poses[n].pose.translation().cast<float>();
    map.scan_index.push_back(n);
    map.scan_begin.push_back(map.points.size());
    for (const Eigen::Vector3f& p : cloud.points) {
      if (p.allFinite()) map.points.push_back(R * p + t);
    }
  }
  map.scan_begin.push_back(map.points.size());
  return map;
}

}  // namespace armap::eval
