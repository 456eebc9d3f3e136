// `armap-pad state [--json]`: the daemon's latest state, once; exit 1 when none arrives in time.
#pragma once

#include "armap/tools/exit_code.hpp"
#include "pad_connection.hpp"

namespace armap::tools::pad {

ExitCode run_state(const PadConnection& connection, bool json, double timeout_s);

}  // namespace armap::tools::pad
