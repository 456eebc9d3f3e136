// ground_truth/visible_map.ply is missing (a bundle from before the simulator wrote it): the
// ground-truth samples the walk could see, cast from the true trajectory and the true mounts
// (core/eval visible_surface.hpp), one pose every kVisibilityPoseStepS.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/eval/map_accuracy.hpp"

namespace armap::tools {

// Five sweeps apart: about half a metre of walking (the office walk: 0.86 m/s), which the other
// rings cover (core/eval README, the fallback's row and its measured effect).
inline constexpr double kVisibilityPoseStepS = 0.5;

// Throws with the file's name when the trajectory or the extrinsics cannot be read.
std::vector<Eigen::Vector3f> cast_visible_surface(const eval::GroundTruthSurface& gt, const std::string& trajectory_path,
                                                  const std::string& extrinsics_path);

}  // namespace armap::tools
