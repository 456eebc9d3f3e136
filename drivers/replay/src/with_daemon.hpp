// --with-daemon (replay_run.hpp): the network decision, the run's private folder and rig, the
// daemon's start, READY=1, the replay, SIGTERM and the recording check.
#pragma once

#include "armap/replay/replay_run.hpp"

namespace armap::replay::detail {

ReplayRunResult replay_with_daemon(const ReplayRunOptions& options);

// Keeps a note in the result and hands it to the caller as it happens.
inline void tell(ReplayRunResult& result, const ReplayRunOptions& options, const std::string& note) {
  result.notes.push_back(note);
  if (options.note) options.note(note);
}

// After the last record: answers triggers while the operator's last press waits for its answer,
// then for the settle time, so the daemon drains before it is stopped.
void finish_session(ReplaySession& session, ReplayRunResult& result, const ReplayRunOptions& options);

// The note for a daemon that never took the emulator to measurement.
std::string imu_never_configured(const config::RigConfig& rig, const ReplayRunOptions& options);

}  // namespace armap::replay::detail
