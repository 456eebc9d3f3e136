#include "armap/daemon/dds/pad_client.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>

#include "armap/daemon/dds/command_messages.hpp"
#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/qos.hpp"
#include "armap/daemon/dds/topics.hpp"

namespace armap::daemon::dds {

namespace {

using Clock = std::chrono::steady_clock;

std::chrono::nanoseconds until(Clock::time_point deadline) {
  return std::max(std::chrono::nanoseconds(0), std::chrono::nanoseconds(deadline - Clock::now()));
}

std::string seconds_text(std::chrono::nanoseconds d) {
  const double s = std::chrono::duration<double>(d).count();
  std::string text = std::to_string(s);
  text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text + " s";
}

}  // namespace

PadClient::PadClient(std::uint32_t domain_id, const std::string& interface, const std::string& rig_name,
                     PadOptions options)
    : rig_name_(rig_name),
      participant_(domain_id, interface, checked(options.security)),
      state_reader_(Topic<armap_msg_DaemonState>(participant_, kStateTopic), state_qos()),
      pose_reader_(Topic<armap_msg_PoseSample>(participant_, kPoseTopic), stream_qos(kPoseDepth)),
      preview_reader_(Topic<armap_msg_MapPreview>(participant_, kMapPreviewTopic), stream_qos(kPreviewDepth)),
      data_waitset_(participant_) {
  if (options.commands) {
    command_writer_.emplace(Topic<armap_msg_Command>(participant_, kCommandTopic), command_qos());
    result_reader_.emplace(Topic<armap_msg_CommandResult>(participant_, kCommandResultTopic), command_qos());
  }
  armap_msg_RigName probe{};
  set_string(probe, rig_name, "rig name");
  data_waitset_.attach(state_reader_);
  data_waitset_.attach(pose_reader_);
  data_waitset_.attach(preview_reader_);
}

bool PadClient::for_this_rig(const char* rig_name) const { return rig_name_.empty() || rig_name_ == rig_name; }

std::size_t PadClient::take_states(std::vector<Sample<armap_msg_DaemonState>>& out) {
  std::vector<Sample<armap_msg_DaemonState>> taken;
  while (state_reader_.take(taken) > 0) {
  }
  std::size_t n = 0;
  for (Sample<armap_msg_DaemonState>& s : taken) {
    const std::string rig(get_string(s->rig_name));
    if (std::find(rigs_seen_.begin(), rigs_seen_.end(), rig) == rigs_seen_.end()) rigs_seen_.push_back(rig);
    if (!for_this_rig(rig.c_str())) continue;
    out.push_back(std::move(s));
    ++n;
  }
  return n;
}

std::size_t PadClient::take_poses(std::vector<Sample<armap_msg_PoseSample>>& out) {
  std::vector<Sample<armap_msg_PoseSample>> taken;
  while (pose_reader_.take(taken, kPoseDepth) > 0) {
  }
  std::size_t n = 0;
  for (Sample<armap_msg_PoseSample>& s : taken) {
    if (!for_this_rig(std::string(get_string(s->rig_name)).c_str())) continue;
    out.push_back(std::move(s));
    ++n;
  }
  return n;
}

std::size_t PadClient::take_previews(std::vector<Sample<armap_msg_MapPreview>>& out) {
  std::vector<Sample<armap_msg_MapPreview>> taken;
  while (preview_reader_.take(taken, kPreviewDepth) > 0) {
  }
  std::size_t n = 0;
  for (Sample<armap_msg_MapPreview>& s : taken) {
    if (!for_this_rig(std::string(get_string(s->rig_name)).c_str())) continue;
    out.push_back(std::move(s));
    ++n;
  }
  return n;
}

bool PadClient::wait_for_data(std::chrono::nanoseconds timeout) { return data_waitset_.wait(timeout) > 0; }

std::optional<Sample<armap_msg_DaemonState>> PadClient::wait_for_state(std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  std::vector<Sample<armap_msg_DaemonState>> states;
  for (;;) {
    take_states(states);
    if (!states.empty()) return std::move(states.back());
    const std::chrono::nanoseconds left = until(deadline);
    if (left.count() == 0) return std::nullopt;
    state_reader_.wait_for_data(left);
  }
}

std::optional<std::string> PadClient::target_rig(Clock::time_point deadline, std::string& detail) {
  // A rig is known once its state has been taken (here or by take_states before): a daemon that
  // is up delivers its transient-local state right after discovery.
  const auto known = [&] {
    if (rig_name_.empty()) return !rigs_seen_.empty();
    return std::find(rigs_seen_.begin(), rigs_seen_.end(), rig_name_) != rigs_seen_.end();
  };
  std::vector<Sample<armap_msg_DaemonState>> states;
  for (;;) {
    take_states(states);  // for rigs_seen_; the samples themselves are not needed here
    if (known()) break;
    const std::chrono::nanoseconds left = until(deadline);
    if (left.count() == 0) {
      const std::string domain = "DDS domain " + std::to_string(domain_id());
      detail = rig_name_.empty() ? "no daemon on " + domain : "no daemon of rig '" + rig_name_ + "' on " + domain;
      detail += " (no state received";
      if (daemons() > 0) detail += "; " + std::to_string(daemons()) + " daemon(s) of other rigs seen";
      detail += ")";
      return std::nullopt;
    }
    state_reader_.wait_for_data(left);
  }
  if (!rig_name_.empty()) return rig_name_;
  if (rigs_seen_.size() > 1 || daemons() > 1) {
    std::string names;
    for (const std::string& r : rigs_seen_) names += (names.empty() ? "" : ", ") + r;
    throw std::runtime_error("several daemons on DDS domain " + std::to_string(domain_id()) + " (" +
                             std::to_string(daemons()) + " seen; rigs heard: " + names + "): name the rig to command");
  }
  return rigs_seen_.front();
}

CommandOutcome PadClient::request(CommandRequest request, std::chrono::nanoseconds timeout) {
  if (!command_writer_) throw std::logic_error("PadClient::request on a client made without commands");
  const Clock::time_point deadline = Clock::now() + timeout;
  if (request.request_id == 0) request.request_id = fresh_request_id();
  CommandOutcome outcome;
  const std::optional<std::string> rig = target_rig(deadline, outcome.detail);
  if (!rig) {
    outcome.status = CommandOutcome::Status::kNoDaemon;
    return outcome;
  }
  outcome.rig_name = *rig;
  const Sample<armap_msg_Command> message = to_message(request, *rig);

  if (!command_writer_->wait_for_readers(1, until(deadline))) {
    outcome.status = CommandOutcome::Status::kNoDaemon;
    outcome.detail = "the daemon of rig '" + *rig + "' publishes its state but takes no commands (no reader of " +
                     command_writer_->topic().name() + ")";
    return outcome;
  }
  if (!result_reader_->wait_for_writers(1, until(deadline))) {
    outcome.status = CommandOutcome::Status::kNoDaemon;
    outcome.detail = "the daemon of rig '" + *rig + "' answers no commands (no writer of " +
                     result_reader_->topic().name() + ")";
    return outcome;
  }

  std::vector<Sample<armap_msg_CommandResult>> results;
  int sends = 0;
  while (Clock::now() < deadline) {
    command_writer_->write(*message);
    ++sends;
    const Clock::time_point resend = std::min(deadline, Clock::now() + kResendInterval);
    while (Clock::now() < resend) {
      result_reader_->wait_for_data(until(resend));
      results.clear();
      while (result_reader_->take(results) > 0) {
      }
      for (const Sample<armap_msg_CommandResult>& r : results) {
        if (r->request_id != request.request_id || get_string(r->rig_name) != *rig) continue;  // another pad's
        std::optional<CommandResultData> data = from_message(*r);
        if (!data) {
          // The daemon answered in a kind this pad does not know: still an answer, and a refusal.
          data = CommandResultData{};
          data->request_id = r->request_id;
          data->kind = request.kind;
          data->reason = std::string(get_string(r->reason));
        }
        outcome.status = CommandOutcome::Status::kAnswered;
        outcome.result = std::move(data);
        return outcome;
      }
    }
  }
  outcome.status = CommandOutcome::Status::kTimedOut;
  outcome.detail = "no answer from the daemon of rig '" + *rig + "' to " + std::string(command_kind_name(request.kind)) +
                   " (request " + std::to_string(request.request_id) + ", sent " + std::to_string(sends) +
                   " time(s)) within " + seconds_text(timeout);
  return outcome;
}

std::uint64_t PadClient::fresh_request_id() {
  static std::random_device device;
  std::uint64_t id = 0;
  while (id == 0) id = (static_cast<std::uint64_t>(device()) << 32U) ^ device();
  return id;
}

}  // namespace armap::daemon::dds
