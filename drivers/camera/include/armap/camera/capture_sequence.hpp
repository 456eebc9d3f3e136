// One press of the capture button, as rig.md "Capture" describes it: assign a capture id, send
// HOST_CAM_TRIGGER (id, lens mask) on the time-server transport, match the TS_CAM_FIRED answer by
// its capture id within time_server.cam_fire_timeout_ms, fetch the lens images of the lenses that
// fired from the camera backend within camera.capture_timeout_ms, and date them all with the fired
// frame's TST. The result is a CaptureEvent (ok / which lens failed / timeout) plus image bytes.
//
// A state machine, never blocking: the daemon's time-server thread feeds it decoded TS_CAM_FIRED
// frames and calls poll() from its loop (on the backend's fds, or by deadline_mono_ns()). All
// `now_mono_ns` values are CLOCK_MONOTONIC; `frame_host_ns` is the transport's receive stamp,
// the clock the PpsOffsetResolver was fed with.
//
// One capture at a time: the operator stands still for each (5-30 s apart); a request while one is
// running is refused. Answers with another capture id (a late answer to an abandoned capture, a
// corrupted id) are counted and ignored.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "armap/config/rig_config.hpp"
#include "armap/types/capture_event.hpp"
#include "armap/camera/camera_backend.hpp"
#include "armap/timeserver/can_transport.hpp"
#include "armap/timeserver/pps_offset_tst.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"
#include "armap/timeserver/ts_messages.hpp"

namespace armap::camera {

struct CaptureSequenceConfig {
  timeserver::TsIds ids;
  int cam_fire_timeout_ms = 50;   // time_server.cam_fire_timeout_ms: trigger sent -> TS_CAM_FIRED
  int capture_timeout_ms = 3000;  // camera.capture_timeout_ms: TS_CAM_FIRED -> every lens image
  std::uint8_t lens_mask = 0x0F;  // the rig's lenses
  std::uint32_t first_capture_id = 1;
};

// The values above from the rig file (lens mask = one bit per lens listed).
CaptureSequenceConfig capture_sequence_config(const config::RigConfig& rig);

struct LensResult {
  bool ok = false;
  std::string why;  // when !ok
  LensImage image;  // when ok
};

struct CaptureResult {
  CaptureEvent event;  // files: the lenses that delivered, lens order; tst_us 0 unless dated
  std::uint8_t requested_mask = 0;
  std::array<LensResult, kLensCount> lenses;  // requested lenses only
  std::string why;                            // empty when ok, otherwise every reason, "; "-joined
  HostNs trigger_mono_ns = 0;
  HostNs fired_mono_ns = 0;  // when TS_CAM_FIRED was handed over; 0 without one
  HostNs done_mono_ns = 0;
};

struct CaptureStats {
  std::uint64_t requests = 0;
  std::uint64_t refused_busy = 0;
  std::uint64_t ok = 0;
  std::uint64_t lens_failed = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t stray_fired = 0;  // TS_CAM_FIRED that matched no capture waiting for one
};

enum class CapturePhase : std::uint8_t { kIdle, kAwaitingFired, kFetching, kResultReady };
const char* to_string(CapturePhase phase);

class CaptureSequence {
 public:
  // Keeps references; all three outlive the sequence.
  CaptureSequence(const CaptureSequenceConfig& config, timeserver::CanTransport& transport, CameraBackend& backend,
                  const timeserver::PpsOffsetResolver& resolver);

  // Starts a capture: the new capture id, or nullopt with a reason while another capture runs or a
  // result waits to be taken. A trigger that cannot be sent ends the capture at once as a timeout
  // (the pad still gets its answer from take_result()).
  std::optional<std::uint32_t> request(HostNs now_mono_ns, std::string* why);
  void on_cam_fired(const timeserver::CamFiredEvent& fired, HostNs frame_host_ns, HostNs now_mono_ns);
  void poll(HostNs now_mono_ns);
  // The finished capture, once; the sequence is idle again afterwards.
  std::optional<CaptureResult> take_result();

  CapturePhase phase() const { return phase_; }
  // When poll() must run next at the latest (the pending timeout), or nullopt.
  std::optional<HostNs> deadline_mono_ns() const;
  std::span<const int> poll_fds() const { return backend_.poll_fds(); }
  const CaptureStats& stats() const { return stats_; }

 private:
  void finish(HostNs now_mono_ns, CaptureStatus status, const std::string& why);

  CaptureSequenceConfig config_;
  timeserver::CanTransport& transport_;
  CameraBackend& backend_;
  const timeserver::PpsOffsetResolver& resolver_;
  CaptureStats stats_;
  CapturePhase phase_ = CapturePhase::kIdle;
  std::uint32_t next_capture_id_;
  std::uint32_t capture_id_ = 0;
  HostNs trigger_mono_ns_ = 0;
  bool have_fired_ = false;
  HostNs fired_mono_ns_ = 0;
  HostNs fired_frame_host_ns_ = 0;
  timeserver::CamFiredEvent fired_{};
  std::optional<TstUs> tst_us_;
  LensFetch fetch_;
  CaptureResult result_;
};

}  // namespace armap::camera
