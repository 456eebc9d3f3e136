// The time-server thread: the CAN transport of the rig file (SocketCAN, or the UNIX-datagram
// transport where there is no CAN), every frame to the pipeline's ring (PPS and pulses build the
// TST timeline there) and to the recorder's (can.log keeps both directions), and the camera's
// capture sequence, which drivers/camera designed to run here: it sends HOST_CAM_TRIGGER on this
// transport and dates TS_CAM_FIRED with this thread's PPS resolver. A finished capture goes to the
// recorder (images, captures.jsonl) and to the DDS thread (the pad's answer).
//
// A transport that is gone (a USB CAN adapter unplugged, the UNIX socket's file removed) goes
// silent or fails; the time server sends ~100 frames a second, so after `kReopenAfterSilentS`
// without one the stage closes the transport and opens it again (SocketCAN finds the interface
// anew, a UNIX socket binds its address anew), retrying at that pace while it cannot, and says so
// once per change. The capture sequence keeps its transport through the swap.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <optional>

#include "armap/camera/camera_backend.hpp"
#include "armap/camera/capture_sequence.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/timeserver/can_transport.hpp"
#include "armap/timeserver/pps_offset_tst.hpp"

namespace armap::daemon {

// The rig's transport (throws std::system_error / std::runtime_error naming the interface or
// the socket address when it cannot be opened).
std::unique_ptr<timeserver::CanTransport> open_can_transport(const config::RigConfig& rig);
// The rig's camera backend: its V4L2 nodes, or the directory of camera.directory.
std::unique_ptr<camera::CameraBackend> open_camera_backend(const config::RigConfig& rig);

class TimeServerStage {
 public:
  static constexpr double kReopenAfterSilentS = 1.0;

  TimeServerStage(const config::RigConfig& rig, DaemonRings& rings, DaemonHealth& health,
                  const std::atomic<bool>& recording);
  ~TimeServerStage();

  void run(const std::atomic<bool>& stop);

 private:
  class LoggingTransport;
  void handle(const timeserver::ReceivedCanFrame& f);
  void serve_capture_requests();
  void finish_capture();
  // Closes and opens the transport when it has been silent too long (or could not be opened).
  void reopen_if_gone(HostNs now_mono);

  config::RigConfig rig_;
  DaemonRings& rings_;
  DaemonHealth& health_;
  const std::atomic<bool>& recording_;
  std::unique_ptr<timeserver::CanTransport> transport_;
  std::unique_ptr<LoggingTransport> logging_transport_;
  std::unique_ptr<camera::CameraBackend> camera_;
  timeserver::PpsOffsetResolver resolver_;
  std::unique_ptr<camera::CaptureSequence> capture_;
  std::optional<std::uint64_t> capture_request_id_;  // of the capture running now
  std::array<timeserver::ReceivedCanFrame, 32> frames_{};
  std::uint64_t last_transport_errors_ = 0;
  std::uint64_t closed_transport_errors_ = 0;  // of the transports closed by reopen_if_gone
  HostNs last_frame_mono_ns_ = 0;  // or of the last (re)open
  TstUs last_pps_tst_us_ = 0;      // of the previous TS_PPS, for lost frames
  std::uint32_t last_pulse_seq_ = 0;
  bool have_pulse_seq_ = false;
  bool reopen_failing_ = false;    // said once until it opens again
  std::uint64_t frames_at_last_reopen_ = 0;
};

}  // namespace armap::daemon
