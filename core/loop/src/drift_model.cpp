#include "armap/loop/drift_model.hpp"

#include <cmath>
#include <stdexcept>

namespace armap::loop {

void validate(const DriftModel& m) {
  for (const double v : {m.translation_floor_m, m.translation_per_m, m.rotation_floor_rad, m.rotation_per_m})
    if (!std::isfinite(v) || v < 0) throw std::invalid_argument("drift model: every field must be finite and >= 0");
}

DriftBound drift_bound(const DriftModel& m, double path_m) {
  const double p = std::abs(path_m);
  return {m.translation_floor_m + m.translation_per_m * p, m.rotation_floor_rad + m.rotation_per_m * p};
}

PoseDifference pose_difference(const Pose3d& a, const Pose3d& b) {
  const Pose3d d = a.inverse() * b;
  return {d.translation().norm(), rotation_angle_between(a.rotation(), b.rotation())};
}

bool within(const PoseDifference& d, const DriftBound& bound) {
  return d.translation_m <= bound.translation_m && d.rotation_rad <= bound.rotation_rad;
}

}  // namespace armap::loop
