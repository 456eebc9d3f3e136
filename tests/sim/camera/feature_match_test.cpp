// The feature test: OpenCV's ORB finds and matches features in the simulator's lens images
// where two views overlap, and the matches are geometrically right.
//   1. Lens 0 and lens 1 of one capture (the forward and the left lens; their fields of view overlap
//      by ~40 deg), the JPEGs and depth PNG the simulator wrote, read by OpenCV: a match is right
//      when lens 0's pixel, moved out by its true depth and into lens 1 by the true lens poses of
//      ground_truth/lens_poses.json, lands within 3 px of its partner.
//   2. The forward lens at two instants of the walk 0.5 s (~0.6 m) apart: the essential matrix by
//      RANSAC from the matches alone recovers the true relative motion of the lens.
// Thresholds: a wrong match lands within 3 px of the true spot by chance with probability
// ~pi 3^2 / (1152 * 1920) ~ 1e-5, so 200 right ones out of a few thousand candidates cannot come
// from luck; the recovered motion agreeing with the truth to 1 deg / 5 deg is the stronger check.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/io/png.hpp"
#include "armap/sim/camera/lens_renderer.hpp"
#include "armap/sim/camera/lens_rays.hpp"
#include "armap/sim/camera/scene_shader.hpp"
#include "armap/sim/scan/scan_simulation.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/types/kannala_brandt.hpp"

namespace armap::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Matches {
  std::vector<cv::Point2f> a, b;
};

// ORB (OpenCV's defaults but 5000 features) in both images, brute-force Hamming matching with
// Lowe's ratio test at 0.8.
Matches orb_matches(const cv::Mat& gray_a, const cv::Mat& gray_b, std::size_t& features_a, std::size_t& features_b) {
  cv::Ptr<cv::ORB> orb = cv::ORB::create(5000);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb->detectAndCompute(gray_a, cv::noArray(), ka, da);
  orb->detectAndCompute(gray_b, cv::noArray(), kb, db);
  features_a = ka.size();
  features_b = kb.size();
  Matches m;
  if (da.empty() || db.empty()) return m;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(da, db, knn, 2);
  for (const auto& pair : knn) {
    if (pair.size() == 2 && pair[0].distance < 0.8f * pair[1].distance) {
      m.a.push_back(ka[static_cast<std::size_t>(pair[0].queryIdx)].pt);
      m.b.push_back(kb[static_cast<std::size_t>(pair[0].trainIdx)].pt);
    }
  }
  return m;
}

Pose3d pose_of(const nlohmann::json& lens) {
  const auto& q = lens.at("q_xyzw");
  const auto& t = lens.at("t");
  return {Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>()),
          Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>())};
}

KannalaBrandt intrinsics_of(const nlohmann::json& lens) {
  const auto& m = lens.at("intrinsics");
  return {m.at("fx").get<double>(), m.at("fy").get<double>(), m.at("cx").get<double>(), m.at("cy").get<double>(),
          m.at("k1").get<double>(), m.at("k2").get<double>(), m.at("k3").get<double>(), m.at("k4").get<double>()};
}

TEST(FeatureMatch, AdjacentLensesOfACaptureMatchWhereTheTrueDepthAndPosesSay) {
  const test::ScratchDir dir("armap_feature_match");
  ScanSimulationOptions opt;
  opt.scene = "office";
  opt.seed = 1;
  opt.duration_s = 5.5;  // the first capture, 4.4 s in
  opt.out_dir = dir.path("bundle");
  opt.write_map = false;
  opt.image_scale = 0.5;
  run_scan_simulation(opt);
  std::ifstream in(opt.out_dir + "/ground_truth/lens_poses.json");
  const nlohmann::json capture = nlohmann::json::parse(in).at("captures").at(0);
  const nlohmann::json &l0 = capture["lenses"][0], &l1 = capture["lenses"][1];
  const cv::Mat a = cv::imread(opt.out_dir + "/" + l0["image"].get<std::string>(), cv::IMREAD_GRAYSCALE);
  const cv::Mat b = cv::imread(opt.out_dir + "/" + l1["image"].get<std::string>(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  ASSERT_EQ(a.cols, 1152);
  ASSERT_EQ(a.rows, 1920);
  // OpenCV reads the 16-bit depth PNG to the same millimetres as core/io (big-endian in the file).
  const std::string depth_path = opt.out_dir + "/" + l0["depth"].get<std::string>();
  const cv::Mat depth = cv::imread(depth_path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16UC1);
  const io::Gray16Image ours = io::read_png_gray16(depth_path);
  ASSERT_EQ(static_cast<std::size_t>(depth.total()), ours.values.size());
  for (std::size_t i = 0; i < ours.values.size(); i += 997) ASSERT_EQ(depth.at<std::uint16_t>(static_cast<int>(i)), ours.values[i]);

  std::size_t fa = 0, fb = 0;
  const Matches m = orb_matches(a, b, fa, fb);
  const FisheyeModel lens0(intrinsics_of(l0)), lens1(intrinsics_of(l1));
  const Pose3d T_map_0 = pose_of(l0), T_1_map = pose_of(l1).inverse();
  std::size_t right = 0, checked = 0;
  for (std::size_t i = 0; i < m.a.size(); ++i) {
    const int u = static_cast<int>(std::lround(m.a[i].x)), v = static_cast<int>(std::lround(m.a[i].y));
    const std::uint16_t mm = depth.at<std::uint16_t>(v, u);
    const std::optional<Eigen::Vector3d> ray = lens0.unproject(Eigen::Vector2d(m.a[i].x, m.a[i].y));
    if (mm == 0 || !ray) continue;
    ++checked;
    const Eigen::Vector3d p_map = T_map_0 * (*ray * (mm * 1e-3));
    const std::optional<Eigen::Vector2d> px = lens1.project(T_1_map * p_map);
    if (px && (*px - Eigen::Vector2d(m.b[i].x, m.b[i].y)).norm() < 3.0) ++right;
  }
  std::printf("ORB: %zu and %zu features, %zu ratio-test matches, %zu with depth, %zu within 3 px of the truth\n", fa,
              fb, m.a.size(), checked, right);
  EXPECT_GT(fa, 2000u);
  EXPECT_GT(fb, 2000u);
  EXPECT_GE(right, 200u);
  EXPECT_GT(static_cast<double>(right), 0.5 * static_cast<double>(checked));
}

// Angle of the rotation between two rotation matrices, rad.
double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(FeatureMatch, TheForwardLensAtTwoNearbyInstantsMatchesOnTheTrueEpipolarGeometry) {
  const config::RigConfig rig = config::load_rig_config(config::default_rig_path());
  const Scene scene = load_scene(scene_path("office"));
  const PeopleModel people(scene.people);
  const RayCaster caster(scene, people);
  const SceneShader shader(scene, people, 1);
  const OperatorTrajectory trajectory(scene, 1, 30.0);
  const config::LensConfig lens = scaled_lens(rig.camera.lenses[0], 0.5);
  const LensRays rays(lens.intrinsics, lens.width, lens.height);
  // Walking down the corridor after the first stop, a quarter of a second apart.
  const double t1 = trajectory.stops().front().t_end_s + 3.0, t2 = t1 + 0.25;
  const Pose3d T_w_1 = trajectory.pose(t1) * lens.T_base_cam, T_w_2 = trajectory.pose(t2) * lens.T_base_cam;
  ASSERT_GT((T_w_2.translation() - T_w_1.translation()).norm(), 0.2) << "the operator is walking";
  const auto gray = [&](const Pose3d& T, double t) {
    const LensImage img = render_lens(caster, rays, shader, {T, t, 1.0});
    cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data())), g;
    cv::cvtColor(rgb, g, cv::COLOR_RGB2GRAY);
    return g;
  };
  const cv::Mat a = gray(T_w_1, t1), b = gray(T_w_2, t2);
  std::size_t fa = 0, fb = 0;
  const Matches m = orb_matches(a, b, fa, fb);
  // Every match against the true motion: the angle between the second ray and the epipolar plane
  // of the first (points of camera 1 map into camera 2 by T_2_1), right within 2 pixels' angle.
  const FisheyeModel model(lens.intrinsics);
  const Pose3d T_2_1 = T_w_2.inverse() * T_w_1;
  const Eigen::Matrix3d E_true = so3_hat(T_2_1.translation().normalized()) * T_2_1.rotation_matrix();
  const double tolerance_rad = 2.0 / lens.intrinsics.fx;
  std::size_t right = 0, both_rays = 0;
  std::vector<cv::Point2d> na, nb;  // within 75 deg of the axis, on the normalised image plane
  for (std::size_t i = 0; i < m.a.size(); ++i) {
    const auto ra = model.unproject(Eigen::Vector2d(m.a[i].x, m.a[i].y));
    const auto rb = model.unproject(Eigen::Vector2d(m.b[i].x, m.b[i].y));
    if (!ra || !rb) continue;
    ++both_rays;
    const Eigen::Vector3d plane = (E_true * *ra).normalized();
    if (std::asin(std::min(1.0, std::abs(plane.dot(*rb)))) < tolerance_rad) ++right;
    if (ra->z() > 0.26 && rb->z() > 0.26) {
      na.emplace_back(ra->x() / ra->z(), ra->y() / ra->z());
      nb.emplace_back(rb->x() / rb->z(), rb->y() / rb->z());
    }
  }
  // And without the truth: the essential matrix by RANSAC from the central matches (1.5 px at the
  // focal length; normalised coordinates stretch off axis) and the motion it gives.
  ASSERT_GT(na.size(), 30u);
  cv::Mat inliers;
  const cv::Mat E = cv::findEssentialMat(na, nb, 1.0, cv::Point2d(0, 0), cv::RANSAC, 0.9999, 1.5 / lens.intrinsics.fx,
                                         inliers);
  ASSERT_EQ(E.rows, 3);
  cv::Mat R, t;
  const int good = cv::recoverPose(E, na, nb, R, t, 1.0, cv::Point2d(0, 0), inliers);
  // OpenCV's motion maps points of the first camera into the second: x2 = R x1 + t.
  Eigen::Matrix3d R_cv;
  Eigen::Vector3d t_cv;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R_cv(r, c) = R.at<double>(r, c);
    t_cv[r] = t.at<double>(r);
  }
  const double rot_err_deg = rotation_angle(R_cv, T_2_1.rotation_matrix()) * kRadToDeg;
  const double dir_err_deg =
      std::acos(std::clamp(t_cv.normalized().dot(T_2_1.translation().normalized()), -1.0, 1.0)) * kRadToDeg;
  std::printf("ORB: %zu and %zu features, %zu matches, %zu on the true epipolar geometry within 2 px; RANSAC on the "
              "%zu central ones: %d inliers, rotation %.3f deg and translation direction %.2f deg from the truth "
              "(the views %.2f m and %.2f deg apart)\n",
              fa, fb, both_rays, right, na.size(), good, rot_err_deg, dir_err_deg, T_2_1.translation().norm(),
              T_2_1.rotation().angularDistance(Eigen::Quaterniond::Identity()) * kRadToDeg);
  EXPECT_GE(right, 300u);
  EXPECT_GT(static_cast<double>(right), 0.6 * static_cast<double>(both_rays));
  EXPECT_GE(good, 30);
  EXPECT_LT(rot_err_deg, 1.0);
  EXPECT_LT(dir_err_deg, 5.0);
}

}  // namespace
}  // namespace armap::sim
