// `armap-pad watch` (the default): the live view until Ctrl-C (or --duration-s). On a terminal
// the screen of watch_view.hpp redrawn about 5 times a second; otherwise one state_line per
// state sample, and a line when the daemon falls silent, so a log of it reads as a history;
// --jsonl: one JSON object per state sample.
#pragma once

#include "armap/tools/exit_code.hpp"
#include "pad_connection.hpp"

namespace armap::tools::pad {

struct WatchOptions {
  double duration_s = 0.0;  // 0: until interrupted
  bool force_lines = false;  // line mode even on a terminal
  // One JSON object per state sample (state_json.hpp, plus "received_host_ns": CLOCK_REALTIME when
  // this pad took it) and one {"pose": {sweep, tst_us, latency_ms}} per pose, for scripts that
  // follow the daemon over time (the fault tests, the soak).
  bool json_lines = false;
};

ExitCode run_watch(const PadConnection& connection, const WatchOptions& options);

}  // namespace armap::tools::pad
