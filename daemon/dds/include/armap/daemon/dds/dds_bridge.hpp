// The daemon's side of DDS, for the one thread of armapd that talks to pads: it publishes the
// state, poses and map previews, and takes commands and answers them (topics and QoS:
// daemon/dds/README.md).
//
// Commands pass through a CommandLedger: a command for another rig is ignored, a repeat of a
// request still in progress is dropped, a repeat of an answered one is answered again from the
// ledger, so take_commands only ever yields a request once and the daemon acts on it once.
//
// Not thread-safe, except wake(): the DDS thread owns the bridge, another thread may wake it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "armap/daemon/dds/command.hpp"
#include "armap/daemon/dds/command_ledger.hpp"
#include "armap/daemon/dds/participant.hpp"
#include "armap/daemon/dds/reader.hpp"
#include "armap/daemon/dds/sample.hpp"
#include "armap/daemon/dds/wait_set.hpp"
#include "armap/daemon/dds/writer.hpp"

namespace armap::daemon::dds {

class DdsBridge {
 public:
  // domain_id: 0..kMaxDomainId; interface: empty = Cyclone's choice, "lo" on a test host, the
  // pad's WiFi interface on the rig; rig_name: the rig file's rig_name (at most 32 bytes), the key
  // of every sample and the address of commands; security: the daemon's DDS Security files, none
  // for no security. Throws std::invalid_argument, DdsError, SecurityError.
  DdsBridge(std::uint32_t domain_id, const std::string& interface, const std::string& rig_name,
            const std::optional<SecurityFiles>& security = std::nullopt);

  const std::string& rig_name() const { return rig_name_; }

  // Zeroed messages with rig_name filled in, for the daemon to fill and publish (fields.hpp has
  // the helpers for their strings and sequences).
  Sample<armap_msg_DaemonState> new_state() const;
  Sample<armap_msg_PoseSample> new_pose() const;
  Sample<armap_msg_MapPreview> new_preview() const;

  // Publish one sample; rig_name must be this bridge's (std::invalid_argument: a sample keyed
  // by another rig would be another rig's state to every pad). DdsError when DDS fails.
  void publish_state(const armap_msg_DaemonState& state);
  void publish_pose(const armap_msg_PoseSample& pose);
  void publish_preview(const armap_msg_MapPreview& preview);

  // Appends the new requests for this rig to `out` (repeats answered or dropped, see above);
  // returns how many it appended.
  std::size_t take_commands(std::vector<CommandRequest>& out);
  // Answers a request (and remembers the answer for its repeats).
  void publish_result(const CommandResultData& result);

  // Sleeps until a command is there to take, wake() is called, or timeout passes. True unless it
  // timed out. A wake() is consumed by the wait it ends.
  bool wait_for_commands(std::chrono::nanoseconds timeout);
  void wake();

  // Pads seen: matched readers of the state.
  std::uint32_t pads() const { return state_writer_.matched_readers(); }

 private:
  void check_rig(const char (&rig_name)[armap_msg_kRigNameMax + 1], const char* what) const;

  std::string rig_name_;
  Participant participant_;
  Writer<armap_msg_DaemonState> state_writer_;
  Writer<armap_msg_PoseSample> pose_writer_;
  Writer<armap_msg_MapPreview> preview_writer_;
  Reader<armap_msg_Command> command_reader_;
  Writer<armap_msg_CommandResult> result_writer_;
  GuardCondition wake_;
  WaitSet waitset_;
  CommandLedger ledger_;
};

}  // namespace armap::daemon::dds
