// The two ways armap-replay runs, from its options to its verdict:
//
//   into a running daemon:  the daemon already runs with the rig (--rig FILE, or the bundle's);
//                           the replay plays into it where it is. Every address the replay needs
//                           must be here (plan_network), else it is refused with what to do.
//   --with-daemon:          the replayer derives a rig for the run (daemon_rig: pty, UNIX CAN
//                           sockets, a camera staging folder), starts the daemon with it and a
//                           notify socket, waits for READY=1, plays, stops it with SIGTERM, and
//                           checks its recording against what was sent (recording_check.hpp).
//                           Where the rig's addresses are not here it makes a private network
//                           namespace for both (network_namespace.hpp); where that is not allowed
//                           (EPERM) it moves the lidars onto the loopback (loopback_rig) and says so.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/replay/recording_check.hpp"
#include "armap/replay/replay_operator.hpp"
#include "armap/replay/replay_session.hpp"
#include "armap/replay/replay_speed.hpp"
#include "armap/replay/replay_summary.hpp"

namespace armap::replay {

enum class NetworkOutcome : std::uint8_t {
  kCurrentNamespace,  // the addresses were here already
  kOwnNamespace,      // a network namespace this run made, with the rig's addresses on its lo
  kLoopbackRig,       // the lidars moved to 127.0.1.N, the host to 127.0.0.1
};
const char* to_string(NetworkOutcome outcome);  // "current-namespace", "own-namespace", "loopback-rig"

struct ReplayRunOptions {
  std::string bundle_dir;
  std::string rig_path;       // --rig: the daemon's rig (default: the bundle manifest's)
  bool loopback_rig = false;  // --loopback-rig: play onto the loopback rig in any case
  ReplaySpeed speed;
  std::chrono::milliseconds imu_configure_timeout{15000};

  bool with_daemon = false;
  std::string record_dir;       // --record: must not exist or be empty (the caller checks)
  std::string daemon_program;   // empty: find_daemon_program("armapd")
  std::vector<std::string> daemon_args;  // appended to armapd's command line
  std::chrono::milliseconds ready_timeout{20000};  // start -> READY=1
  std::chrono::milliseconds stop_timeout{20000};   // SIGTERM -> exit
  // After the last record (before SIGTERM, or the end): the daemon drains its sockets and reads
  // the pty before it goes away; triggers are still answered.
  std::chrono::milliseconds settle{1000};

  // The operator who presses capture at the bundle's recorded capture requests
  // (replay_operator.hpp), made once the daemon is up, inside the network namespace the run chose,
  // from the daemon's rig (its DDS domain, interface and name). Owned by the caller, alive until
  // run_replay returns. Empty: the recorded requests are skipped.
  std::function<ReplayOperator*(const config::RigConfig& daemon_rig)> make_operator;
  std::chrono::milliseconds operator_timeout{15000};  // after the last record: the last press's answer

  // Faults injected while playing (fault_spec.hpp), and the seed of their random bytes.
  std::vector<Fault> faults;
  std::uint32_t fault_seed = 1;
  // Where the bytes actually sent are kept (sent_log_files.hpp); empty: --with-daemon logs them in
  // its private folder for the check and removes them with it, a replay into a running daemon
  // does not log them.
  std::string sent_log_dir;

  std::function<void(const std::string&)> note;  // what the run decided, as it decides it
  std::function<void(const ReplayProgress&)> progress;
};

struct DaemonOutcome {
  std::string program;
  std::vector<std::string> command;  // argv as run
  long pid = -1;
  bool ready = false;
  double ready_after_s = 0;
  bool stopping_seen = false;     // STOPPING=1 received
  std::optional<int> wait_status;
  std::string exit_description;   // "exited with status 0"
  std::string failure;            // empty when it started, ran and exited 0
};

struct ReplayRunResult {
  std::string refusal;  // not empty: refused before anything was sent
  NetworkOutcome network = NetworkOutcome::kCurrentNamespace;
  std::vector<std::string> notes;
  std::optional<ReplaySummary> summary;
  std::optional<DaemonOutcome> daemon;
  std::optional<RecordingCheck> recording;
  std::vector<FaultTimeline> faults;  // each injected fault: when it began and ended, what it did

  // Nothing refused or aborted, the daemon (if started) ran and exited 0, and its recording holds
  // everything sent.
  bool ok() const;
};

// The rig the replay plays to before any namespace decision: --rig, else the bundle's; moved to
// the loopback with --loopback-rig. Throws (missing bundle, unreadable rig) naming the path.
config::RigConfig replay_target_rig(const std::string& bundle_dir, const std::string& rig_path, bool loopback);

// Throws what the session throws (the bundle, a socket, the pty) naming the cause.
ReplayRunResult run_replay(const ReplayRunOptions& options);

}  // namespace armap::replay
