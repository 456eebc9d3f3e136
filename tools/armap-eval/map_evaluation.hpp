// The map part of armap-eval, shared by `armap-eval map` and `armap-eval BUNDLE DIR`: read the
// ground truth and the estimate, optionally align, measure (core/eval map_accuracy.hpp), draw
// error_topview.png and error_histogram.png, and give the figures as JSON and as table lines.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "armap/tools/progress.hpp"
#include "armap/types/pose.hpp"

namespace armap::tools {

struct MapEvalRequest {
  std::string gt_path, est_path;
  // The ground-truth samples the walk could see. Empty: visible_map.ply beside gt_path if it is
  // there, else cast from gt_trajectory_path with gt_extrinsics_path (both beside gt_path unless
  // given), else completeness is skipped (and said so).
  std::string visible_path, gt_trajectory_path, gt_extrinsics_path;
  // Moves the estimate into the ground truth's frame before anything else (armap-eval BUNDLE DIR:
  // the trajectory's SE(3) alignment, since the mapping's map frame is its own).
  Pose3d T_gt_est_initial;
  bool align = false;  // then point-to-plane ICP from there
  std::string out_dir;  // the PNGs go here; empty: no pictures
  double ignore_above_m = 0.2, complete_within_m = 0.05;
};

struct MapEvalOutcome {
  nlohmann::json json;  // eval_map.json's body (without tool/version)
  std::string table;    // lines of the summary table
  Pose3d T_gt_est;      // what moved the estimate: the initial pose, refined by ICP when asked
};

// Throws (io::IoError, eval::EvalError, std::runtime_error) with a message naming the file for
// any input that cannot be read or used. progress: updated per stage between fraction_begin and
// fraction_end of the whole run.
MapEvalOutcome evaluate_map_files(const MapEvalRequest& request, ProgressReporter& progress, double fraction_begin = 0,
                                  double fraction_end = 1);

}  // namespace armap::tools
