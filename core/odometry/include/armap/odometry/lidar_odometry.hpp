// Lidar-inertial odometry after paper IV-B: per-ring features (c1, c2, filters) of each lidar,
// de-skew with the gyro, an IMU + constant-velocity prior, and point-to-line / point-to-plane
// registration against a bounded local feature map, with degeneracy and health verdicts.
//
// One sweep in, one pose out. No threads, no I/O: the same class runs in the daemon and offline,
// and the same input gives the same output bit for bit. OdometryFrontEnd (odometry_front_end.hpp)
// feeds it from the raw sample stream; use this class directly when sweeps are already formed.
#pragma once

#include <memory>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/types/imu_sample.hpp"
#include "armap/features/feature_extractor.hpp"
#include "armap/odometry/gyro_bias_estimator.hpp"
#include "armap/odometry/imu_buffer.hpp"
#include "armap/odometry/lidar_mount_calibration.hpp"
#include "armap/odometry/motion_filter.hpp"
#include "armap/odometry/odometry_params.hpp"
#include "armap/odometry/odometry_result.hpp"
#include "armap/odometry/sweep_assembler.hpp"
#include "armap/odometry/sweep_motion.hpp"

namespace armap::odometry {

// Told when each stage of a sweep ends, so a benchmark or tool can time them without the
// odometry reading a clock itself.
enum class Stage : std::uint8_t { kFeatures, kDeskew, kRegistration, kMapUpdate };
class StageObserver {
 public:
  virtual ~StageObserver() = default;
  virtual void stage_done(Stage stage) = 0;
};

class LidarOdometry {
 public:
  LidarOdometry(const config::RigConfig& rig, const OdometryParams& params = {});

  void add_imu(const ImuSample& sample);
  // Newest IMU sample time (0 before any): what the front end waits on.
  TstUs imu_newest_tst_us() const { return imu_.newest_tst_us(); }
  bool imu_covers(TstUs from_tst_us, TstUs to_tst_us) const { return imu_.covers(from_tst_us, to_tst_us); }

  // `sweep.scans` in their lidar frames, `sweep.scans[i].lidar_id` indexing rig().lidars.
  void process(const Sweep& sweep, OdometryResult& out);
  // The input ended: a mount calibration still collecting decides on what it has (reported only;
  // the poses already out keep the mounts they were made with).
  void end_of_input();

  void set_observer(StageObserver* observer) { observer_ = observer; }
  // Where the mount calibration's solves run (lidar_mount_calibration.hpp); nullptr: inline. The
  // poses are the same either way: each solve is decided on a fixed later sweep.
  void set_mount_solve_runner(MountSolveRunner* runner) { mount_.set_runner(runner); }
  // The registration's correspondence search on the caller's threads (scan_to_map.hpp); the poses
  // are the one-thread poses bit for bit.
  void set_range_runner(RangeRunner run) { registration_.set_range_runner(std::move(run)); }
  const registration::FeatureMap& map() const { return map_; }
  const ImuBufferCounters& imu_counters() const { return imu_.counters(); }
  const OdometryParams& params() const { return params_; }
  // The mount calibration's outcome, and the lidar mounts in use (calibrated or nominal).
  const MountCalibrationResult& mount_calibration() const { return mount_.result(); }
  const config::RigConfig& rig() const { return rig_; }

 private:
  struct Prior {
    Pose3d T_map_base;
    Eigen::Quaterniond delta_rotation = Eigen::Quaterniond::Identity();  // since the last sweep
    bool from_imu = false;
    registration::PosePrior registration_prior;  // the filter's pose and its information
  };
  Prior predict(TstUs reference_tst_us);
  // The registration's pose with the filter's prior, and the scan's own information about it.
  registration::RegistrationResult register_sweep(const Prior& prior, const Pose3d& initial);
  Eigen::Matrix<double, 6, 6> scan_information(const registration::RegistrationResult& r) const;
  // velocity_ref: of base, in base at the sweep's reference time.
  SweepMotion motion_over(const Sweep& sweep, const Prior& prior, const Eigen::Vector3d& velocity_ref,
                          bool& imu_used) const;
  void extract_features(const Sweep& sweep, OdometryResult& out);
  void deskew_features(const Sweep& sweep, const SweepMotion& motion);
  void deskew_scan(const Sweep& sweep, const SweepMotion& motion, OdometryResult& out);
  void calibrate_mount(const Sweep& sweep, OdometryResult& out);
  void judge(const Prior& prior, int enabled_lidars, OdometryResult& out);
  void update_map(const Pose3d& T_map_base);
  void notify(Stage stage) {
    if (observer_ != nullptr) observer_->stage_done(stage);
  }
  Pose3d initial_pose() const;

  config::RigConfig rig_;
  OdometryParams params_;
  features::FeatureExtractor extractor_;
  registration::FeatureMap map_;
  registration::ScanToMapRegistration registration_;
  ImuBuffer imu_;
  GyroBiasEstimator bias_;  // stillness (and the bias learnt at stops, reported beside the filter's)
  MotionFilter filter_;
  LidarMountCalibration mount_;
  int lead_lidar_ = 0;
  int other_lidar_ = -1;
  TstUs first_stamp_tst_us_ = 0;
  StageObserver* observer_ = nullptr;

  bool initialised_ = false;
  TstUs last_stamp_tst_us_ = 0;
  Pose3d last_T_map_base_;
  Eigen::Vector3d rate_rad_s_ = Eigen::Vector3d::Zero();    // base at the last stamp
  int lost_in_row_ = 0;

  // Per-sweep buffers, reused.
  std::vector<features::ScanFeatures> scan_features_;  // per scan of the sweep
  std::vector<LidarPoint> deskew_scratch_;
  std::vector<Eigen::Vector3f> edges_base_, planars_base_, scratch_;
  std::vector<Eigen::Vector3f> edges_map_, planars_map_;
  std::vector<Eigen::Vector3f> other_edges_base_, other_planars_base_;  // during mount calibration
};

}  // namespace armap::odometry
