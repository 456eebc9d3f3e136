#include "armap/io/kitti_rings.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace armap::io {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRotationNs = 1.0e8;  // KITTI's HDL-64E spins at 10 Hz
constexpr int kMaxRings = 128;         // FeatureExtractor's limit
// A ring's first return can jitter to just below 2 pi before its azimuth settles near 0; that wrap
// must not start another ring. Real rings hold over 1000 returns (1126 the fewest, seq 00 frame 0).
constexpr std::size_t kMinRingPoints = 8;

}  // namespace

Scan kitti_scan_from_cloud(const PointCloud& cloud, TstUs stamp_tst_us, KittiRingStats* stats) {
  const std::size_t n = cloud.points.size();
  const bool with_intensity = cloud.intensity.size() == n;
  std::vector<double> phi(n);
  std::vector<int> laser(n);
  int lasers = n > 0 ? 1 : 0;
  std::size_t ring_start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    double a = std::atan2(static_cast<double>(p.y()), static_cast<double>(p.x()));
    if (a < 0) a += kTwoPi;
    // A non-finite point keeps its predecessor's azimuth: it neither starts a ring nor ends one
    // (the extractor marks it invalid).
    if (!std::isfinite(a)) a = i > 0 ? phi[i - 1] : 0.0;
    phi[i] = a;
    if (i > 0 && phi[i] < phi[i - 1] - std::numbers::pi && i - ring_start >= kMinRingPoints) {
      ++lasers;
      ring_start = i;
    }
    laser[i] = lasers - 1;
  }
  if (lasers > kMaxRings) {
    throw std::invalid_argument("kitti_scan_from_cloud: " + std::to_string(lasers) +
                                " azimuth wraps, not KITTI's per-laser point order (at most 128 rings)");
  }
  Scan scan;
  scan.stamp_tst_us = stamp_tst_us;
  scan.frame = ScanFrame::kLidar;
  scan.complete = true;
  scan.points.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    LidarPoint& q = scan.points[i];
    q.x = cloud.points[i].x();
    q.y = cloud.points[i].y();
    q.z = cloud.points[i].z();
    q.intensity = with_intensity ? cloud.intensity[i] : 0.0f;
    q.ring = static_cast<std::uint16_t>(lasers - 1 - laser[i]);  // KITTI: top beam first
    q.dt_ns = static_cast<std::int32_t>(std::lround(phi[i] / kTwoPi * kRotationNs));
  }
  if (stats != nullptr) {
    stats->rings = lasers;
    stats->points = static_cast<std::uint32_t>(n);
  }
  return scan;
}

}  // namespace armap::io
