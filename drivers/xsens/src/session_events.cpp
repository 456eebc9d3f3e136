#include "armap/xsens/session_events.hpp"

namespace armap::xsens {

std::string_view session_state_name(SessionState s) {
  switch (s) {
    case SessionState::kClosed:
      return "closed";
    case SessionState::kConfiguring:
      return "configuring";
    case SessionState::kMeasuring:
      return "measuring";
  }
  return "?";
}

std::string_view session_event_kind_name(SessionEventKind k) {
  switch (k) {
    case SessionEventKind::kStateChanged:
      return "state";
    case SessionEventKind::kOpenFailed:
      return "open-failed";
    case SessionEventKind::kDeviceInfo:
      return "device-info";
    case SessionEventKind::kWakeUp:
      return "wake-up";
    case SessionEventKind::kCommandTimeout:
      return "command-timeout";
    case SessionEventKind::kCommandFailed:
      return "command-failed";
    case SessionEventKind::kDeviceError:
      return "device-error";
    case SessionEventKind::kConfigMismatch:
      return "config-mismatch";
    case SessionEventKind::kDisconnected:
      return "disconnected";
    case SessionEventKind::kNoData:
      return "no-data";
    case SessionEventKind::kDataResumed:
      return "data-resumed";
    case SessionEventKind::kBadMessage:
      return "bad-message";
  }
  return "?";
}

}  // namespace armap::xsens
