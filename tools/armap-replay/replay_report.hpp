// What armap-replay prints: the replay's summary per stream, the daemon's run and the check of its
// recording, as text (stdout) or as one --json document (README "Tool output as JSON").
#pragma once

#include <nlohmann/json.hpp>

#include "armap/replay/replay_run.hpp"

namespace armap::tools::replay_report {

void print_text(const replay::ReplayRunResult& result);
nlohmann::json to_json(const replay::ReplayRunResult& result);

}  // namespace armap::tools::replay_report
