#include "odometry_folder.hpp"

#include <cstdio>

#include "armap/eval/trajectory.hpp"
#include "armap/io/pcd.hpp"

namespace armap::bench {

std::size_t for_each_odometry_scan(const std::filesystem::path& dir,
                                   const std::function<void(const OdometryFolderScan&)>& fn) {
  const std::vector<eval::StampedPose> poses = eval::load_tum_trajectory((dir / "trajectory.tum").string());
  std::size_t read = 0;
  for (std::size_t n = 0; n < poses.size(); ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.pcd", n);
    const std::filesystem::path pcd = dir / "scans" / name;
    if (!std::filesystem::exists(pcd)) continue;
    const io::PointCloud cloud = io::read_pcd(pcd.string());
    fn({n, seconds_to_tst(poses[n].t_s), poses[n].pose, &cloud});
    ++read;
  }
  return read;
}

Scan xyz_scan(const io::PointCloud& cloud) {
  Scan scan;
  scan.frame = ScanFrame::kBase;
  scan.points.reserve(cloud.points.size());
  for (const Eigen::Vector3f& p : cloud.points) {
    LidarPoint q;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
    scan.points.push_back(q);
  }
  return scan;
}

}  // namespace armap::bench
