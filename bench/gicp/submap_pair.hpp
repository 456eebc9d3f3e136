// Two overlapping submaps of a simulated walk, the input of the GICP bench: each is the de-skewed
// RS-16 revolutions of both lidars (rig mounts) at a run of poses of the operator's walk, with 1 cm
// range noise and the scene's people, expressed in the frame of its middle pose. The second submap
// is the walk's revisit of the first one's place (a loop candidate), so the two see the same
// surfaces from other viewpoints at another time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"

namespace armap::gicp::bench {

struct SubmapPairSpec {
  std::string scene = "office";
  double target_time_s = 10.0;        // middle of the first submap
  double revisit_after_s = 30.0;      // the revisit is searched from this long after...
  double revisit_window_s = 60.0;     // ...for this long: the closest pose of the walk
  double span_s = 1.0;                // each submap: poses over this long
  double pose_step_s = 0.2;           // one revolution of each lidar every this long
  double range_noise_m = 0.01;
  std::uint64_t seed = 1;
};

struct SubmapPair {
  std::vector<Eigen::Vector3f> target, source;  // raw points, each in its submap frame
  Pose3d T_target_source;                       // the truth
  double target_time_s = 0.0, source_time_s = 0.0;
  double revisit_distance_m = 0.0;  // between the two middle poses
};

SubmapPair make_submap_pair(const SubmapPairSpec& spec = {});

}  // namespace armap::gicp::bench
