// What the odometry says about one sweep.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "armap/types/pose.hpp"
#include "armap/types/scan.hpp"
#include "armap/features/feature_params.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace armap::odometry {

enum class Health : std::uint8_t {
  kTracking,  // registered against the map with every input present
  kDegraded,  // a pose was estimated but something is missing or weak (see flags)
  kLost,      // the registration was rejected; the pose is the prior (IMU + constant velocity)
};
const char* to_string(Health health);

// Why a sweep is degraded or lost (bit set).
enum OdometryFlag : std::uint32_t {
  kFlagNoImu = 1u << 0,           // IMU did not cover the sweep: rotation from the last motion
  kFlagLidarMissing = 1u << 1,    // fewer lidars than enabled contributed
  kFlagIncompleteScan = 1u << 2,  // a rotation lost packets or was cut short
  kFlagDegenerate = 1u << 3,      // weak directions held at the prior
  kFlagJump = 1u << 4,            // correction of the prior beyond the jump thresholds
  kFlagFewMatches = 1u << 5,
  kFlagHighResidual = 1u << 6,
  kFlagNotConverged = 1u << 7,
  kFlagMapReset = 1u << 8,        // the local map was rebuilt after a lost stretch
  kFlagFirstSweep = 1u << 9,      // map started here
  kFlagStandingStill = 1u << 10,  // informational: the gyro bias is being refreshed
  kFlagMountCalibrated = 1u << 11,  // informational: the other lidar's mount calibration was decided here
};
std::string describe_flags(std::uint32_t flags);  // "no_imu,degenerate" ("" if none)

struct OdometryResult {
  TstUs stamp_tst_us = 0;  // the sweep's reference time
  Pose3d T_map_base;
  Health health = Health::kTracking;
  std::uint32_t flags = 0;
  int lidars = 0;                    // lidars that contributed
  bool redeskewed = false;           // de-skewed and registered twice (the velocity changed during the sweep)
  features::FeatureCounts features;  // summed over the sweep's lidars
  registration::RegistrationResult registration;
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  // of base, in base at stamp
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  std::size_t map_edges = 0, map_planars = 0;
  Scan deskewed;  // every point of the sweep in base at stamp_tst_us (frame kBase, dt_ns from the stamp)
};

}  // namespace armap::odometry
