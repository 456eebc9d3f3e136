// `armap-eval sharpness ODOM_DIR ...`: the map sharpness of an odometry run (core/eval
// map_sharpness.hpp), for captures without ground truth.
#pragma once

#include <string>

#include "armap/tools/cli11.hpp"

#include "armap/eval/map_sharpness.hpp"
#include "armap/tools/exit_code.hpp"

namespace armap::tools {

struct SharpnessOptions {
  std::string dir, ply_path, json_path;
  eval::SharpnessParams params;
  bool allow_partial = false;  // measure a run that did not complete
};

// Adds the `sharpness` subcommand to app, its options into `options`.
CLI::App* declare_sharpness(CLI::App& app, SharpnessOptions& options);
// Throws on bad input, like armap-eval's run().
ExitCode run_sharpness(const SharpnessOptions& options);

}  // namespace armap::tools
