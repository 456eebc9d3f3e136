#include "armap/daemon/dds/dds_bridge.hpp"

#include <stdexcept>

#include "armap/daemon/dds/command_messages.hpp"
#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/qos.hpp"
#include "armap/daemon/dds/topics.hpp"

namespace armap::daemon::dds {

namespace {

// The rig name as a key, checked once here rather than at every publish.
std::string checked_rig_name(const std::string& rig_name) {
  armap_msg_RigName probe{};
  set_string(probe, rig_name, "rig name");
  if (rig_name.empty()) throw std::invalid_argument("rig name is empty");
  return rig_name;
}

}  // namespace

DdsBridge::DdsBridge(std::uint32_t domain_id, const std::string& interface, const std::string& rig_name,
                     const std::optional<SecurityFiles>& security)
    : rig_name_(checked_rig_name(rig_name)),
      participant_(domain_id, interface, checked(security)),
      state_writer_(Topic<armap_msg_DaemonState>(participant_, kStateTopic), state_qos()),
      pose_writer_(Topic<armap_msg_PoseSample>(participant_, kPoseTopic), stream_qos(kPoseDepth)),
      preview_writer_(Topic<armap_msg_MapPreview>(participant_, kMapPreviewTopic), stream_qos(kPreviewDepth)),
      command_reader_(Topic<armap_msg_Command>(participant_, kCommandTopic), command_qos()),
      result_writer_(Topic<armap_msg_CommandResult>(participant_, kCommandResultTopic), command_qos()),
      wake_(participant_),
      waitset_(participant_) {
  waitset_.attach(command_reader_);
  waitset_.attach(wake_);
}

Sample<armap_msg_DaemonState> DdsBridge::new_state() const {
  Sample<armap_msg_DaemonState> s;
  set_string(s->rig_name, rig_name_, "rig name");
  return s;
}

Sample<armap_msg_PoseSample> DdsBridge::new_pose() const {
  Sample<armap_msg_PoseSample> s;
  set_string(s->rig_name, rig_name_, "rig name");
  s->orientation[3] = 1.0;  // the identity, not the zero quaternion
  return s;
}

Sample<armap_msg_MapPreview> DdsBridge::new_preview() const {
  Sample<armap_msg_MapPreview> s;
  set_string(s->rig_name, rig_name_, "rig name");
  return s;
}

void DdsBridge::check_rig(const char (&rig_name)[armap_msg_kRigNameMax + 1], const char* what) const {
  if (get_string(rig_name) != rig_name_) {
    throw std::invalid_argument(std::string(what) + " for rig '" + std::string(get_string(rig_name)) +
                                "' published by the bridge of rig '" + rig_name_ + "'");
  }
}

void DdsBridge::publish_state(const armap_msg_DaemonState& state) {
  check_rig(state.rig_name, "state");
  state_writer_.write(state);
}

void DdsBridge::publish_pose(const armap_msg_PoseSample& pose) {
  check_rig(pose.rig_name, "pose");
  pose_writer_.write(pose);
}

void DdsBridge::publish_preview(const armap_msg_MapPreview& preview) {
  check_rig(preview.rig_name, "map preview");
  preview_writer_.write(preview);
}

std::size_t DdsBridge::take_commands(std::vector<CommandRequest>& out) {
  std::vector<Sample<armap_msg_Command>> taken;
  while (command_reader_.take(taken) > 0) {
  }
  std::size_t appended = 0;
  for (const Sample<armap_msg_Command>& m : taken) {
    if (get_string(m->rig_name) != rig_name_) continue;  // another rig's pad
    const std::optional<CommandRequest> request = from_message(*m);
    if (!request) {
      // A kind this daemon does not know: say so rather than leave the pad waiting.
      CommandResultData refusal;
      refusal.request_id = m->request_id;
      refusal.ok = false;
      refusal.reason = "unknown command kind " + std::to_string(enum_value(m->kind));
      Sample<armap_msg_CommandResult> answer = to_message(refusal, rig_name_);
      set_enum_value(answer->kind, enum_value(m->kind));  // echo what was asked, not a kind it did not ask for
      result_writer_.write(*answer);
      continue;
    }
    switch (ledger_.admit(request->request_id)) {
      case CommandLedger::Seen::kNew:
        out.push_back(*request);
        ++appended;
        break;
      case CommandLedger::Seen::kInProgress:
        break;
      case CommandLedger::Seen::kAnswered:
        result_writer_.write(*to_message(*ledger_.answer_of(request->request_id), rig_name_));
        break;
    }
  }
  return appended;
}

void DdsBridge::publish_result(const CommandResultData& result) {
  const Sample<armap_msg_CommandResult> m = to_message(result, rig_name_);
  ledger_.record(result);
  result_writer_.write(*m);
}

bool DdsBridge::wait_for_commands(std::chrono::nanoseconds timeout) {
  const bool woke = waitset_.wait(timeout) > 0;
  if (wake_.triggered()) wake_.reset();
  return woke;
}

void DdsBridge::wake() { wake_.trigger(); }

}  // namespace armap::daemon::dds
