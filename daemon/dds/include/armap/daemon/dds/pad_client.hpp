// The pad's side of DDS (armap-pad): the daemon's state, poses and map previews, and commands
// answered by request id.
//
// A command is only sent once the daemon's command reader and result writer are both matched
// (volatile samples reach only readers already known), and sent again with the same request id
// every kResendInterval until its result comes: the daemon's result writer may not have
// discovered this pad's reader when it answered the first one (discovery is per direction), and
// the daemon's CommandLedger answers a repeat without acting twice.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "armap/daemon/dds/command.hpp"
#include "armap/daemon/dds/participant.hpp"
#include "armap/daemon/dds/reader.hpp"
#include "armap/daemon/dds/sample.hpp"
#include "armap/daemon/dds/wait_set.hpp"
#include "armap/daemon/dds/writer.hpp"

namespace armap::daemon::dds {

struct CommandOutcome {
  enum class Status {
    kAnswered,  // result holds the daemon's answer (ok or not)
    kNoDaemon,  // no daemon for the rig was found within the timeout (detail says what was missing)
    kTimedOut,  // sent, but no answer within the timeout
  };
  Status status = Status::kTimedOut;
  std::optional<CommandResultData> result;
  std::string rig_name;  // the daemon it was for
  std::string detail;    // for kNoDaemon and kTimedOut: a sentence for the operator
};

struct PadOptions {
  // DDS Security's files of this pad (security.hpp): the pad's for commands, the viewer's to only
  // read; none: no security (a secure daemon's domain then ignores this client altogether).
  std::optional<SecurityFiles> security;
  // false: no command writer nor result reader (armap-pad state and watch): a viewer's
  // permissions allow neither, and a client that only reads should not hold them.
  bool commands = true;
};

class PadClient {
 public:
  static constexpr std::chrono::milliseconds kResendInterval{1000};

  // rig_name: the daemon to talk to; empty = whichever one is there (a command is refused when
  // several are). Throws std::invalid_argument, DdsError (a writer the permissions do not allow:
  // "Not Allowed By Security"), SecurityError (a bad security file, named).
  PadClient(std::uint32_t domain_id, const std::string& interface, const std::string& rig_name,
            PadOptions options = {});

  // The newest state of the rig not taken yet, waiting up to timeout for one; nullopt on
  // timeout. On a fresh client that is the daemon's latest: the state is transient-local, and a
  // daemon that is up delivers it within milliseconds of discovery.
  std::optional<Sample<armap_msg_DaemonState>> wait_for_state(std::chrono::nanoseconds timeout);

  // Sends request (to rig_name, or to the one daemon there is) and waits up to timeout for its
  // result. request.request_id 0 is replaced by fresh_request_id(). Throws std::runtime_error when
  // no rig was named and several daemons answer, std::length_error for an argument too long,
  // std::logic_error on a client made without commands.
  CommandOutcome request(CommandRequest request, std::chrono::nanoseconds timeout);

  // What arrived for the rig (any rig when none was named), appended; return how many.
  std::size_t take_states(std::vector<Sample<armap_msg_DaemonState>>& out);
  std::size_t take_poses(std::vector<Sample<armap_msg_PoseSample>>& out);
  std::size_t take_previews(std::vector<Sample<armap_msg_MapPreview>>& out);
  // Sleeps until a state, pose or preview is there to take, or timeout passes.
  bool wait_for_data(std::chrono::nanoseconds timeout);

  // Daemons seen (matched state writers, of any rig).
  std::uint32_t daemons() const { return state_reader_.matched_writers(); }
  const std::string& rig_name() const { return rig_name_; }
  std::uint32_t domain_id() const { return participant_.domain_id(); }

  // A random 64-bit request id, never 0 (from std::random_device: unique across pads and runs
  // without coordination; a collision needs ~2^32 requests).
  static std::uint64_t fresh_request_id();

 private:
  bool for_this_rig(const char* rig_name) const;
  // The rig a command goes to: rig_name_, else the only daemon's, learnt from its state.
  std::optional<std::string> target_rig(std::chrono::steady_clock::time_point deadline, std::string& detail);

  std::string rig_name_;
  Participant participant_;
  Reader<armap_msg_DaemonState> state_reader_;
  Reader<armap_msg_PoseSample> pose_reader_;
  Reader<armap_msg_MapPreview> preview_reader_;
  std::optional<Writer<armap_msg_Command>> command_writer_;      // PadOptions::commands
  std::optional<Reader<armap_msg_CommandResult>> result_reader_;
  WaitSet data_waitset_;
  std::vector<std::string> rigs_seen_;  // rigs whose state this client has taken
};

}  // namespace armap::daemon::dds
