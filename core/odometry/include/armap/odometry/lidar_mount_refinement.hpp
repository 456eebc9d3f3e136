// Refines the mounting of the other lidars relative to the lead (horizontal) one while the operator
// stands still at the start of a walk.
//
// The rig file holds the lidars' *nominal* mounting; a real backpack is off by millimetres and a
// tenth of a degree (the simulator mounts them 5 mm / 0.15 deg off, seeded). The two lidars then
// disagree by ~2.6 cm at 10 m, the registration settles on a compromise that shifts with the
// scene, and the walk drifts: measured on the campus seed-2 walk (120 s), ATE 3.3 cm with both
// lidars on nominal mounts, 1.1 cm with the horizontal lidar alone, 1.4 cm with both on their
// true mounts. What matters is the mounts' agreement with each other, and that can be measured
// from the data: while the rig stands still, the lead lidar alone builds the map, the other
// lidar's features of the still sweeps are pooled (they all share one base pose) and registered
// against that map; the pose correction it needs is the correction of its mount. A walk that does
// not start with a stand keeps the nominal mounts (reported).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "armap/core/pose.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace armap::odometry {

struct MountRefinementParams {
  bool enabled = true;
  int map_sweeps = 5;       // still sweeps of the lead lidar alone before pooling starts
  int pooled_sweeps = 15;   // still sweeps of the other lidar pooled for the estimate
  double give_up_s = 10.0;  // no stand by then: keep the nominal mounts
  // A correction beyond these is not a mounting tolerance but a failed estimate: refused.
  double max_translation_m = 0.03;
  double max_rotation_rad = 0.0175;  // 1 deg
};

enum class MountRefinementState : std::uint8_t { kCollecting, kRefined, kRefused, kSkipped };
const char* to_string(MountRefinementState state);

struct MountRefinementResult {
  MountRefinementState state = MountRefinementState::kCollecting;
  Pose3d correction;  // new T_base_lidar = correction * nominal T_base_lidar (base frame)
  registration::RegistrationResult registration;
};

class LidarMountRefinement {
 public:
  explicit LidarMountRefinement(const MountRefinementParams& params = {});

  bool collecting() const { return result_.state == MountRefinementState::kCollecting; }
  // One sweep during collection: `still` from the lidar's own motion test, `elapsed_s` since the
  // first sweep; the other lidar's features are in base (nominal mount) at the sweep's stamp.
  // Returns true when the estimate is made (or given up) with this sweep.
  bool add_sweep(bool still, double elapsed_s, const Pose3d& T_map_base, const registration::FeatureMap& lead_map,
                 const std::vector<Eigen::Vector3f>& other_edges_base,
                 const std::vector<Eigen::Vector3f>& other_planars_base,
                 const registration::RegistrationParams& registration_params);
  const MountRefinementResult& result() const { return result_; }

 private:
  MountRefinementParams params_;
  int still_sweeps_ = 0;
  Pose3d still_pose_;
  std::vector<Eigen::Vector3f> edges_, planars_;
  MountRefinementResult result_;
};

}  // namespace armap::odometry
