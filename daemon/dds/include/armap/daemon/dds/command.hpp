// Commands and their results as plain C++ values, what the daemon and the pad deal in; the
// generated C messages (armap_msg_Command, armap_msg_CommandResult) stay inside this library
// (command_messages.hpp converts).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace armap::daemon::dds {

enum class CommandKind { kStartSession, kStopSession, kCapture };

// "start", "stop", "capture": the pad's subcommand names.
std::string_view command_kind_name(CommandKind kind);

struct CommandRequest {
  std::uint64_t request_id = 0;  // chosen by the pad, random; a repeat is the same request
  CommandKind kind = CommandKind::kStartSession;
  std::string argument;          // START_SESSION: the session name (may be empty)
};

struct LensResult {
  std::uint8_t lens = 0;
  bool ok = false;
  std::string reason;  // empty when ok
};

// What a CAPTURE produced (all zero for other commands).
struct CaptureResult {
  std::uint32_t capture_id = 0;
  std::int64_t tst_us = 0;
  std::array<double, 3> position{};     // x y z, metres, map frame
  std::array<double, 4> orientation{};  // quaternion x y z w
  std::vector<LensResult> lenses;
};

struct CommandResultData {
  std::uint64_t request_id = 0;
  CommandKind kind = CommandKind::kStartSession;
  bool ok = false;
  std::string reason;       // why not when !ok; a remark otherwise
  CaptureResult capture;
  std::string bundle_path;  // the session's bundle (START_SESSION, CAPTURE)
};

}  // namespace armap::daemon::dds
