// What the MTi-3 session reports: its state transitions and everything that went wrong, as
// events with a plain-text reason (for the daemon's log and health topic), and running counts.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "armap/xsens/mtdata2_parser.hpp"

namespace armap::xsens {

enum class SessionState : std::uint8_t {
  kClosed,       // no port; waiting for the reopen backoff
  kConfiguring,  // port open, going through GoToConfig .. GoToMeasurement
  kMeasuring,    // MTData2 flowing to the callbacks
};
std::string_view session_state_name(SessionState s);

enum class SessionEventKind : std::uint8_t {
  kStateChanged,    // from -> to, with the reason
  kOpenFailed,      // open() failed; text = errno text
  kDeviceInfo,      // DeviceID and FirmwareRevision
  kWakeUp,          // the device (re)booted and said WakeUp; answered with WakeUpAck
  kCommandTimeout,  // a request went unanswered; it is resent
  kCommandFailed,   // a request failed for good (timeouts or an Error answer); the port is reopened
  kDeviceError,     // the device sent Error (0x42), decoded
  kConfigMismatch,  // the device applied something other than what we asked for
  kDisconnected,    // hangup, read error, or the device path went away
  kNoData,          // measuring, but silent for data_timeout
  kDataResumed,     // bytes again after kNoData
  kBadMessage,      // MTData2 that did not parse cleanly or lacked the rig's outputs (rate-limited)
};
std::string_view session_event_kind_name(SessionEventKind k);

struct SessionEvent {
  SessionEventKind kind = SessionEventKind::kStateChanged;
  SessionState from = SessionState::kClosed;  // kStateChanged
  SessionState to = SessionState::kClosed;
  std::uint8_t mid = 0;         // the request concerned (kCommand*, kDeviceError)
  std::uint8_t error_code = 0;  // kDeviceError
  std::string text;
};

struct SessionStats {
  std::uint64_t bytes_read = 0;
  std::uint64_t measurement_bytes = 0;  // handed to on_raw
  std::uint64_t samples = 0;            // handed to on_sample
  std::uint64_t incomplete_messages = 0;
  std::uint64_t config_state_messages = 0;  // MTData2 seen while configuring (ignored)
  std::uint64_t framer_garbage_bytes = 0;
  std::uint64_t framer_bad_checksums = 0;
  std::uint64_t opens = 0;
  std::uint64_t disconnects = 0;
  std::uint64_t command_timeouts = 0;
  std::uint64_t device_errors = 0;
  Mtdata2Counters mtdata2;
};

}  // namespace armap::xsens
