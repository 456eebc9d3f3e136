// The IMU thread: xsens::Mti3Session on the rig's serial port (configure, stream, reopen after an
// unplug), its measurement bytes exactly as read to the recorder's ring, its parsed samples to the
// pipeline's. Session events become notices (the supervisor logs them) and the IMU's health state.
#pragma once

#include <atomic>
#include <memory>

#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/xsens/mti3_session.hpp"

namespace armap::daemon {

class ImuStage {
 public:
  ImuStage(const config::RigConfig& rig, DaemonRings& rings, DaemonHealth& health, const std::atomic<bool>& recording);

  void run(const std::atomic<bool>& stop);

 private:
  void on_raw(std::span<const std::uint8_t> bytes);
  void on_sample(const ImuSample& sample);
  void on_event(const xsens::SessionEvent& event);

  DaemonRings& rings_;
  DaemonHealth& health_;
  const std::atomic<bool>& recording_;
  std::unique_ptr<xsens::Mti3Session> session_;
};

}  // namespace armap::daemon
