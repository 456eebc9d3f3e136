#include "armap/daemon/dds/command.hpp"

namespace armap::daemon::dds {

std::string_view command_kind_name(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStartSession: return "start";
    case CommandKind::kStopSession: return "stop";
    case CommandKind::kCapture: return "capture";
  }
  return "unknown";
}

}  // namespace armap::daemon::dds
