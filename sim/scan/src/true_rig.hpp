// The rig as it really is: the nominal mounting of every sensor plus a small seeded error, the
// way a real backpack differs from its drawing. Odometry and calibration are tested against it.
#pragma once

#include "armap/config/rig_config.hpp"
#include "armap/sim/common/random.hpp"

namespace armap::sim {

struct MountingError {
  double lidar_translation_sigma_m = 0.005;  // per axis, clamped to 3 sigma
  double lidar_rotation_sigma_rad = 0.0026;  // 0.15 deg per axis
  double lens_translation_sigma_m = 0.003;
  double lens_rotation_sigma_rad = 0.0017;  // 0.1 deg
};

config::RigConfig perturb_mountings(const config::RigConfig& nominal, const MountingError& error, Random& rng);

}  // namespace armap::sim
