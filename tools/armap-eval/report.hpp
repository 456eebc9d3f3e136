// What armap-eval measured, and its two renderings: the table for people and the JSON for scripts.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "armap/eval/ate.hpp"
#include "armap/eval/rpe.hpp"

namespace armap::tools {

struct EvalReport {
  std::string ref_path, est_path;
  std::size_t ref_poses = 0, est_poses = 0;
  eval::AlignMode align = eval::AlignMode::kSE3;
  double duration_s = 0, path_length_m = 0;
  eval::AteResult ate;
  eval::RpeResult drift;
  double rpe_delta_s = 0;
  eval::RpeDeltaResult rpe;
};

std::string format_table(const EvalReport& r);
// One printf-formatted line of a table (at most 320 characters), for every armap-eval table.
__attribute__((format(printf, 1, 2))) std::string line(const char* fmt, ...);
nlohmann::json to_json(const EvalReport& r);

}  // namespace armap::tools
