// `armap-pad watch` (the default): the live view until Ctrl-C (or --duration-s). On a terminal
// the screen of watch_view.hpp redrawn about 5 times a second; otherwise one state_line per
// state sample, and a line when the daemon falls silent, so a log of it reads as a history.
#pragma once

#include "armap/tools/exit_code.hpp"
#include "pad_connection.hpp"

namespace armap::tools::pad {

struct WatchOptions {
  double duration_s = 0.0;  // 0: until interrupted
  bool force_lines = false;  // line mode even on a terminal
};

ExitCode run_watch(const PadConnection& connection, const WatchOptions& options);

}  // namespace armap::tools::pad
