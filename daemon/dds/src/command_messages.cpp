#include "armap/daemon/dds/command_messages.hpp"

#include <algorithm>
#include <string>

#include "armap/daemon/dds/fields.hpp"

namespace armap::daemon::dds {

armap_msg_CommandKind to_message(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStartSession: return armap_msg_COMMAND_START_SESSION;
    case CommandKind::kStopSession: return armap_msg_COMMAND_STOP_SESSION;
    case CommandKind::kCapture: return armap_msg_COMMAND_CAPTURE;
  }
  return armap_msg_COMMAND_START_SESSION;
}

std::optional<CommandKind> from_message(const armap_msg_CommandKind& kind) {
  switch (enum_value(kind)) {
    case armap_msg_COMMAND_START_SESSION: return CommandKind::kStartSession;
    case armap_msg_COMMAND_STOP_SESSION: return CommandKind::kStopSession;
    case armap_msg_COMMAND_CAPTURE: return CommandKind::kCapture;
    default: return std::nullopt;
  }
}

Sample<armap_msg_Command> to_message(const CommandRequest& request, std::string_view rig_name) {
  Sample<armap_msg_Command> m;
  set_string(m->rig_name, rig_name, "rig name");
  m->request_id = request.request_id;
  m->kind = to_message(request.kind);
  set_string(m->argument, request.argument, "command argument");
  return m;
}

std::optional<CommandRequest> from_message(const armap_msg_Command& message) {
  const std::optional<CommandKind> kind = from_message(message.kind);
  if (!kind) return std::nullopt;
  return CommandRequest{message.request_id, *kind, std::string(get_string(message.argument))};
}

Sample<armap_msg_CommandResult> to_message(const CommandResultData& result, std::string_view rig_name) {
  Sample<armap_msg_CommandResult> m;
  set_string(m->rig_name, rig_name, "rig name");
  m->request_id = result.request_id;
  m->kind = to_message(result.kind);
  m->ok = result.ok;
  set_text(m->reason, result.reason);
  m->capture_id = result.capture.capture_id;
  m->tst_us = result.capture.tst_us;
  std::copy(result.capture.position.begin(), result.capture.position.end(), m->position);
  std::copy(result.capture.orientation.begin(), result.capture.orientation.end(), m->orientation);
  const auto lenses = resize_sequence(m->lenses, result.capture.lenses.size(), armap_msg_kMaxLenses);
  for (std::size_t i = 0; i < lenses.size(); ++i) {
    const LensResult& lens = result.capture.lenses[i];
    lenses[i].lens = lens.lens;
    lenses[i].ok = lens.ok;
    set_text(lenses[i].reason, lens.reason);
  }
  set_string(m->bundle_path, result.bundle_path, "bundle path");
  return m;
}

std::optional<CommandResultData> from_message(const armap_msg_CommandResult& message) {
  const std::optional<CommandKind> kind = from_message(message.kind);
  if (!kind) return std::nullopt;
  CommandResultData r;
  r.request_id = message.request_id;
  r.kind = *kind;
  r.ok = message.ok;
  r.reason = std::string(get_string(message.reason));
  r.capture.capture_id = message.capture_id;
  r.capture.tst_us = message.tst_us;
  std::copy(std::begin(message.position), std::end(message.position), r.capture.position.begin());
  std::copy(std::begin(message.orientation), std::end(message.orientation), r.capture.orientation.begin());
  for (const armap_msg_LensStatus& lens : view_sequence(message.lenses)) {
    r.capture.lenses.push_back(LensResult{lens.lens, lens.ok, std::string(get_string(lens.reason))});
  }
  r.bundle_path = std::string(get_string(message.bundle_path));
  return r;
}

}  // namespace armap::daemon::dds
