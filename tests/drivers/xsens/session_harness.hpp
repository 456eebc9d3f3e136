// Shared pieces of the session tests: a temporary directory for the symlinked device name, the
// rig's IMU configuration, a session whose callbacks record everything, and its events by kind.
#pragma once

#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/xsens/mti3_session.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::xsens::testing {

struct TempDir : ::armap::test::ScratchDir {
  TempDir() : ScratchDir("armap-xsens") {}
};

// The rig file's IMU session as the daemon runs it (its timeouts, attempts and backoff).
inline Mti3SessionConfig rig_file_session_config() {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  const std::string rig = std::string(src ? src : ".") + "/firmware_config/rig.yaml";
  return session_config_from_rig(config::load_rig_config(rig).imu);
}

// The same on `device_path`, with shorter waits so the pty tests run in seconds.
inline Mti3SessionConfig rig_session_config(const std::string& device_path) {
  Mti3SessionConfig c = rig_file_session_config();
  c.device_path = device_path;
  c.ack_timeout = std::chrono::milliseconds(150);
  c.reopen_backoff_min = std::chrono::milliseconds(30);
  c.reopen_backoff_max = std::chrono::milliseconds(300);
  c.path_check_period = std::chrono::milliseconds(50);
  return c;
}

inline std::vector<const SessionEvent*> events_of_kind(const std::vector<SessionEvent>& events, SessionEventKind k) {
  std::vector<const SessionEvent*> out;
  for (const auto& e : events) {
    if (e.kind == k) out.push_back(&e);
  }
  return out;
}

struct RecordingSession {
  explicit RecordingSession(Mti3SessionConfig config)
      : session(std::move(config),
                Mti3SessionCallbacks{
                    [this](const ImuSample& s, const Mtdata2Values&) { samples.push_back(s); },
                    [this](std::span<const std::uint8_t> b, HostNs) { raw.insert(raw.end(), b.begin(), b.end()); },
                    [this](const SessionEvent& e) { events.push_back(e); }}) {}

  // Drives the session until `done()` or the timeout; true when done.
  bool run_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      session.run_once(std::chrono::milliseconds(10));
    }
    return true;
  }
  std::vector<const SessionEvent*> of_kind(SessionEventKind k) const { return events_of_kind(events, k); }
  std::string log() const {
    std::string s;
    for (const auto& e : events) {
      s += std::string(session_event_kind_name(e.kind)) + " [" + std::string(session_state_name(e.from)) + "->" +
           std::string(session_state_name(e.to)) + "] " + e.text + "\n";
    }
    return s;
  }

  std::vector<ImuSample> samples;
  std::vector<std::uint8_t> raw;
  std::vector<SessionEvent> events;
  Mti3Session session;  // last: its callbacks use the members above
};

}  // namespace armap::xsens::testing
