// `armap-eval map --gt GT.ply --est MAP.ply [--align] [--visible VIS.ply] [--out DIR]`: the
// paper's table I metric for one map (map_evaluation.hpp); eval_map.json and two PNGs in DIR.
#pragma once

#include <string>

#include "armap/tools/cli11.hpp"
#include "armap/tools/exit_code.hpp"
#include "map_evaluation.hpp"

namespace armap::tools {

struct MapCommandOptions {
  MapEvalRequest request;
  bool quiet = false;
};

CLI::App* declare_map(CLI::App& app, MapCommandOptions& options);
ExitCode run_map(const MapCommandOptions& options);

}  // namespace armap::tools
