// Shared pieces of the session tests: a temporary directory for the symlinked device name, the
// rig's IMU configuration, and a session whose callbacks record everything.
#pragma once

#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/drivers/xsens/mti3_session.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::xsens::testing {

struct TempDir : ::armap::test::ScratchDir {
  TempDir() : ScratchDir("armap-xsens") {}
};

inline Mti3SessionConfig rig_session_config(const std::string& device_path) {
  const char* src = std::getenv("ARMAP_SOURCE_DIR");
  const std::string rig = std::string(src ? src : ".") + "/firmware_config/rig.yaml";
  Mti3SessionConfig c = session_config_from_rig(config::load_rig_config(rig).imu);
  c.device_path = device_path;
  c.ack_timeout = std::chrono::milliseconds(150);
  c.reopen_backoff_min = std::chrono::milliseconds(30);
  c.reopen_backoff_max = std::chrono::milliseconds(300);
  c.path_check_period = std::chrono::milliseconds(50);
  return c;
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
  std::vector<const SessionEvent*> of_kind(SessionEventKind k) const {
    std::vector<const SessionEvent*> out;
    for (const auto& e : events) {
      if (e.kind == k) out.push_back(&e);
    }
    return out;
  }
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
