// `armap-eval BUNDLE DIR` beyond the trajectory: whatever else the mapping run left in DIR is
// measured against BUNDLE/ground_truth, and what is not there is reported as skipped.
//   DIR/map.ply    -> map error and completeness (map_evaluation.hpp), ghosts (stable_map map_eval)
//   DIR/mounts.yaml -> each lidar's mount against ground_truth/extrinsics.yaml
//   DIR/loops.json  -> precision of the accepted loops against the true relative poses
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "armap/tools/progress.hpp"
#include "armap/types/pose.hpp"

namespace armap::tools {

struct RunEvalRequest {
  std::string bundle_dir, run_dir;
  Pose3d T_gt_est;       // the trajectory's SE(3) alignment: brings DIR's map frame onto the truth's
  bool align_map = false;  // refine it by point-to-plane ICP of the map
  bool skip_map = false;   // --no-map: do not evaluate map.ply (it is the slow part)
};

// Wrong loop: the registered relative pose is farther than this from the true one.
inline constexpr double kLoopWrongTranslationM = 0.1;
inline constexpr double kLoopWrongRotationDeg = 1.0;
// True revisit: at least this share of each submap within 0.2 m of the other at the true pose
// (core/loop/README.md "true revisit", the loop bench's definition).
inline constexpr double kTrueRevisitOverlap = 0.5;

// Adds "map", "ghosts", "mounts", "loops" and "skipped" to `json` and their lines to `table`.
// A piece whose estimate is in DIR but whose ground truth is missing is an error naming the file.
void evaluate_run_pieces(const RunEvalRequest& request, nlohmann::json& json, std::string& table,
                         ProgressReporter& progress);

}  // namespace armap::tools
