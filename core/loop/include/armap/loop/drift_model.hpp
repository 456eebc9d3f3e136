// How far the odometry may have drifted over a stretch of walking, as a bound on the correction a
// loop may imply: a loop that moves its two submaps further apart than the odometry can have drifted
// between them is not the place the odometry walked to, however well it registers (twin rooms,
// repeating bays). The defaults are a few times the drift measured on the simulated walks
// (core/loop/README.md, "Odometry drift").
#pragma once

#include "armap/types/pose.hpp"

namespace armap::loop {

struct DriftModel {
  double translation_floor_m = 0.10;    // allowed at zero path: registration error and the submap's own extent
  double translation_per_m = 0.01;      // of the path walked between the two submaps
  double rotation_floor_rad = 0.0175;   // 1 deg
  double rotation_per_m = 0.00087;      // 0.05 deg per metre walked
};

struct DriftBound {
  double translation_m = 0, rotation_rad = 0;
};

// The magnitude of a^-1 * b: translation norm and rotation angle.
struct PoseDifference {
  double translation_m = 0, rotation_rad = 0;
};

// std::invalid_argument for a negative or non-finite field.
void validate(const DriftModel& model);
// The bound after `path_m` of walking (path_m < 0 is taken as its magnitude).
DriftBound drift_bound(const DriftModel& model, double path_m);
PoseDifference pose_difference(const Pose3d& a, const Pose3d& b);
bool within(const PoseDifference& d, const DriftBound& bound);

}  // namespace armap::loop
