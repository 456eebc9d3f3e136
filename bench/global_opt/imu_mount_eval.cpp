// The IMU-against-lidar mount estimate (core/global_opt imu_mount) on a simulated bundle and a
// trajectory of it (armap-map's or armap-odom's trajectory.tum, T_map_base with the rig file's
// horizontal-lidar mount): the estimate against the truth the simulator wrote
// (ground_truth/extrinsics.yaml) and the trajectory's ATE before and after the correction.
//
//   imu_mount_eval BUNDLE TRAJECTORY.tum [--rotation-window S] [--translation-window S]
//                  [--prior-translation M]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "armap/bundle_input/sensor_input.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/eval/association.hpp"
#include "armap/eval/ate.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/global_opt/imu_mount.hpp"

using namespace armap;

namespace {
std::vector<eval::StampedPose> corrected(const std::vector<eval::StampedPose>& est, const Pose3d& C) {
  std::vector<eval::StampedPose> out = est;
  for (auto& p : out) p.pose = p.pose * C;
  return out;
}
double ate_cm(const std::vector<eval::StampedPose>& est, const std::vector<eval::StampedPose>& ref) {
  const auto pairs = eval::associate(est, ref, 0.02);
  return 100.0 * eval::compute_ate(pairs).translation_m.rmse;
}
void print_pose(const char* what, const Pose3d& C) {
  const Eigen::Vector3d t = 1000.0 * C.translation();
  const Eigen::Vector3d r = so3_log(C.rotation()) * 180.0 / M_PI;
  std::printf("%-10s t = [%7.2f %7.2f %7.2f] mm   r = [%7.3f %7.3f %7.3f] deg\n", what, t.x(), t.y(), t.z(), r.x(),
              r.y(), r.z());
}
}  // namespace

int run(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s BUNDLE TRAJECTORY.tum [--rotation-window S] [--translation-window S] [--prior-translation M]\n", argv[0]);
    return 2;
  }
  const std::string bundle = argv[1];
  global_opt::ImuMountParams params;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--rotation-window")) params.rotation_window_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--translation-window")) params.translation_window_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--prior-translation")) params.prior_translation_sigma_m = std::atof(argv[i + 1]);
    else { std::fprintf(stderr, "unknown option %s\n", argv[i]); return 2; }
  }
  bundle_input::SensorInput input(bundle, {});
  const Pose3d nominal = input.rig().lidars.at(0).T_base_lidar;
  std::vector<ImuSample> imu;
  bundle_input::SensorEvent event;
  while (input.next(event)) {
    if (event.kind == bundle_input::SensorEvent::Kind::kImu) imu.push_back(event.imu);
  }
  const std::vector<eval::StampedPose> est = eval::load_tum_trajectory(argv[2]);
  std::vector<TstUs> stamps;
  std::vector<Pose3d> poses;
  for (const auto& p : est) {
    stamps.push_back(seconds_to_tst(p.t_s));
    poses.push_back(p.pose);
  }
  std::string why;
  const auto m = global_opt::estimate_imu_mount(stamps, poses, imu, params, &why);
  if (!m) {
    std::printf("no estimate: %s\n", why.c_str());
    return 1;
  }
  const config::RigConfig truth = config::load_rig_config(bundle + "/ground_truth/extrinsics.yaml");
  const Pose3d C_true = nominal * truth.lidars.at(0).T_base_lidar.inverse();
  print_pose("estimate", m->correction);
  print_pose("truth", C_true);
  print_pose("error", C_true.inverse() * m->correction);
  std::printf("sigma      t = [%7.2f %7.2f %7.2f] mm   r = [%7.3f %7.3f %7.3f] deg\n", 1000 * m->sigma_translation_m.x(),
              1000 * m->sigma_translation_m.y(), 1000 * m->sigma_translation_m.z(), m->sigma_rotation_rad.x() * 180 / M_PI,
              m->sigma_rotation_rad.y() * 180 / M_PI, m->sigma_rotation_rad.z() * 180 / M_PI);
  std::printf("observed   t = [%d %d %d]   r = [%d %d %d]\n", m->translation_observed[0], m->translation_observed[1],
              m->translation_observed[2], m->rotation_observed[0], m->rotation_observed[1], m->rotation_observed[2]);
  std::printf("windows rotation %zu (%zu out, rms %.4f deg), translation %zu (%zu out, rms %.2f mm/s)\n",
              m->rotation_windows, m->rotation_outliers, m->rotation_rms_rad * 180 / M_PI, m->translation_windows,
              m->translation_outliers, 1000 * m->translation_rms_m_s);
  std::printf("gyro bias [%.5f %.5f %.5f] rad/s, accel bias [%.4f %.4f %.4f] -> [%.4f %.4f %.4f], g [%.4f %.4f %.4f]\n",
              m->gyro_bias.x(), m->gyro_bias.y(), m->gyro_bias.z(), m->accel_bias_start.x(), m->accel_bias_start.y(),
              m->accel_bias_start.z(), m->accel_bias_end.x(), m->accel_bias_end.y(), m->accel_bias_end.z(),
              m->gravity_map.x(), m->gravity_map.y(), m->gravity_map.z());
  const std::vector<eval::StampedPose> ref = eval::load_tum_trajectory(bundle + "/ground_truth/trajectory.tum");
  std::printf("ATE: as given %.3f cm, corrected %.3f cm, with the true correction %.3f cm\n", ate_cm(est, ref),
              ate_cm(corrected(est, m->correction), ref), ate_cm(corrected(est, C_true), ref));
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imu_mount_eval: %s\n", e.what());
    return 1;
  }
}
