// A DaemonState as JSON (`armap-pad state --json`): the members are the IDL's field names,
// enumerators by name (message_names.hpp), times as in the IDL (host ns, seconds).
#pragma once

#include <nlohmann/json.hpp>

#include "armap.h"

namespace armap::tools::pad {

nlohmann::json state_json(const armap_msg_DaemonState& state);

}  // namespace armap::tools::pad
