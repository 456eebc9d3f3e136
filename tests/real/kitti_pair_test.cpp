// Scan-to-scan registration on real HDL-64E data: KITTI odometry seq 00 frames 0 and 1
// (ARMAP_SHARED_DATA/kitti00_pair, CC BY-NC-SA: read in place, skipped when absent). Frame 0's
// features make the map, frame 1's are registered against it from the identity prior, and the
// result is compared with the ground-truth relative pose Tr^-1 * P0^-1 * P1 * Tr (SOURCE.md:
// t = (0.859, 0.047, 0.022) m). The bounds and the measurements behind them are in
// docs/real-data-odometry.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "armap/features/feature_extractor.hpp"
#include "armap/io/kitti_bin.hpp"
#include "armap/io/kitti_rings.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace armap {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 57.29577951308232;

fs::path pair_dir() {
  const char* root = std::getenv("ARMAP_SHARED_DATA");
  if (root == nullptr) return {};
  const fs::path p = fs::path(root) / "kitti00_pair";
  return fs::is_regular_file(p / "000000.bin") ? p : fs::path();
}

// 12 numbers, row-major 3x4 [R | t].
Pose3d pose_from_row(std::istream& in) {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) in >> R(r, c);
    in >> t(r);
  }
  if (!in) throw std::runtime_error("KITTI pose: expected 12 numbers");
  // The files keep 7 digits: re-orthonormalise before the rotation is used as one.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return Pose3d(Eigen::Matrix3d(svd.matrixU() * svd.matrixV().transpose()), t);
}

// Lidar-frame motion of frame i+1 in frame i, i = 0 .. count-1: Tr^-1 * P_i^-1 * P_i+1 * Tr.
std::vector<Pose3d> ground_truth_motions(const fs::path& dir, int count) {
  std::ifstream gt(dir / "KITTI_00_gt.txt");
  std::vector<Pose3d> P;
  for (int i = 0; i <= count; ++i) P.push_back(pose_from_row(gt));
  std::ifstream calib(dir / "calib_Tr.txt");
  std::string tag;
  calib >> tag;                            // "Tr:"
  const Pose3d Tr = pose_from_row(calib);  // velodyne -> camera 0
  std::vector<Pose3d> out;
  for (int i = 0; i < count; ++i) out.push_back(Tr.inverse() * P[i].inverse() * P[i + 1] * Tr);
  return out;
}

struct Features {
  std::vector<Eigen::Vector3f> edges, planars;
  features::FeatureCounts counts;
  int rings = 0;
};

Features features_of(const fs::path& bin, const features::FeatureParams& params) {
  io::KittiRingStats rs;
  const Scan scan = io::kitti_scan_from_cloud(io::read_kitti_bin(bin.string(), io::KittiBinLayout::kXyz), 0, &rs);
  features::FeatureExtractor extractor(params);
  features::ScanFeatures f;
  extractor.extract(scan, f);
  Features out;
  out.rings = rs.rings;
  out.counts = f.counts;
  for (const LidarPoint& p : f.edges) out.edges.emplace_back(p.x, p.y, p.z);
  for (const LidarPoint& p : f.planars) out.planars.emplace_back(p.x, p.y, p.z);
  return out;
}

// The HDL-64E's parameters where the RS-16 defaults assume otherwise (docs/real-data-odometry.md):
// its range noise (KITTI: ~2 cm) is twice the simulated RS-16's 1 cm, so the edge noise floor is
// 4 sigma of that. Its azimuth step (0.18 deg) is close to the RS-16's 0.2 deg, so the neighbour gap
// (1 deg) and theta2 (0.57 deg) keep their meaning.
features::FeatureParams hdl64_params() {
  features::FeatureParams p;
  p.min_edge_offset_m = 0.08;
  p.max_range_m = 120.0;
  return p;
}

struct PairError {
  double translation_m, rotation_deg;
};

PairError error_of(const Pose3d& est, const Pose3d& gt) {
  const Pose3d e = gt.inverse() * est;
  return {e.translation().norm(), Eigen::AngleAxisd(e.rotation()).angle() * kRadToDeg};
}

TEST(KittiPair, ScanToScanRegistrationMatchesGroundTruth) {
  const fs::path dir = pair_dir();
  if (dir.empty()) GTEST_SKIP() << "kitti00_pair not present under ARMAP_SHARED_DATA";
  const std::vector<Pose3d> gt = ground_truth_motions(dir, 2);
  const Pose3d& gt01 = gt[0];
  const double motion_m = gt01.translation().norm();
  ASSERT_NEAR(motion_m, 0.86, 0.01);  // SOURCE.md

  const features::FeatureParams params = hdl64_params();
  const Features f0 = features_of(dir / "000000.bin", params);
  const Features f1 = features_of(dir / "000001.bin", params);
  EXPECT_EQ(f0.rings, 64);
  EXPECT_EQ(f1.rings, 64);
  std::printf("frame 0: %u points, %u edges, %u planars; frame 1: %u points, %u edges, %u planars\n", f0.counts.points,
              f0.counts.edges, f0.counts.planars, f1.counts.points, f1.counts.edges, f1.counts.planars);

  registration::FeatureMap map;
  map.insert(FeatureKind::kEdge, f0.edges);
  map.insert(FeatureKind::kPlanar, f0.planars);
  registration::RegistrationParams rp;
  // From the identity the features start 0.86 m off and need 11 Gauss-Newton steps (measured);
  // the odometry's 10 assume its constant-velocity prior, a few cm off.
  rp.max_iterations = 30;
  // And LOAM's matching (5 neighbours, 5 cm plane tolerance): the odometry's stricter default
  // (8, 3 cm; core/registration/README.md "Correspondences") trades this 0.86 m basin for accuracy
  // against a nearby prior. The default is checked from the constant-velocity prior below.
  rp.match.neighbours = 5;
  rp.match.plane_max_distance_m = 0.05;
  registration::ScanToMapRegistration reg(rp);
  // Constant-velocity-like prior: the ground-truth motion of the next frame pair (1 -> 2), what a
  // constant-velocity model would carry over from a neighbouring interval.
  const Pose3d cv_prior = gt[1];
  struct Case {
    const char* name;
    Pose3d prior;
  };
  std::vector<registration::RegistrationResult> results;
  for (const Case& c : {Case{"identity", Pose3d::identity()}, Case{"constant velocity", cv_prior}}) {
    const registration::RegistrationResult r = reg.align(map, f1.edges, f1.planars, c.prior);
    const PairError e = error_of(r.T_map_base, gt01);
    const PairError p = error_of(c.prior, gt01);
    std::printf(
        "%-17s prior: est t = (%.4f %.4f %.4f) m, converged %d after %d steps (%d searches), %d edge + %d "
        "planar matches, planar rms %.4f m\n",
        c.name, r.T_map_base.translation().x(), r.T_map_base.translation().y(), r.T_map_base.translation().z(),
        r.converged, r.iterations, r.correspondence_searches, r.edge_matches, r.planar_matches, r.planar_rms_m);
    std::printf("  error vs ground truth: %.4f m (%.1f %% of %.3f m), %.4f deg (prior: %.4f m, %.4f deg)\n",
                e.translation_m, 100.0 * e.translation_m / motion_m, motion_m, e.rotation_deg, p.translation_m,
                p.rotation_deg);
    EXPECT_TRUE(r.converged) << c.name;
    EXPECT_FALSE(r.degenerate) << c.name;
    results.push_back(r);
  }
  std::printf("gt t = (%.4f %.4f %.4f) m, %.4f deg\n", gt01.translation().x(), gt01.translation().y(),
              gt01.translation().z(), Eigen::AngleAxisd(gt01.rotation()).angle() * kRadToDeg);
  // Both priors end in the same pose: the identity start is inside the basin (no local minimum).
  const PairError spread = error_of(results[0].T_map_base, results[1].T_map_base);
  std::printf("identity vs constant-velocity result: %.4f m, %.4f deg\n", spread.translation_m, spread.rotation_deg);
  EXPECT_LT(spread.translation_m, 0.01);
  EXPECT_LT(spread.rotation_deg, 0.05);
  // Against the ground truth the estimate is 0.185 m short along the motion (0.68 of 0.86 m). An
  // independent dense point-to-plane ICP of all points (docs/real-data-odometry.md) lands on the
  // same 0.679 m from either prior, so the shortfall is between these two files and KITTI's poses,
  // not in the features or the registration. The bounds hold that measurement with a margin of a
  // quarter: a registration worse than the data allows (or diverged) fails.
  const PairError e = error_of(results[0].T_map_base, gt01);
  EXPECT_LT(e.translation_m, 0.23);
  EXPECT_LT(e.rotation_deg, 0.3);
  // The default matching from the constant-velocity prior lands on the same pose.
  registration::RegistrationParams defaults;
  defaults.max_iterations = 30;
  const registration::RegistrationResult d = registration::ScanToMapRegistration(defaults).align(map, f1.edges, f1.planars, cv_prior);
  const PairError to_loam = error_of(d.T_map_base, results[1].T_map_base);
  std::printf("default matching vs LOAM's from the constant-velocity prior: %.4f m, %.4f deg\n",
              to_loam.translation_m, to_loam.rotation_deg);
  EXPECT_TRUE(d.converged);
  EXPECT_LT(to_loam.translation_m, 0.01);
  EXPECT_LT(to_loam.rotation_deg, 0.05);
}

}  // namespace
}  // namespace armap
