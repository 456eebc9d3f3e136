#include "armap/daemon/time_server_stage.hpp"

#include <poll.h>

#include <cmath>
#include <variant>
#include <vector>

#include "armap/camera/directory_camera_backend.hpp"
#include "armap/camera/v4l2_camera_backend.hpp"
#include "armap/daemon/host_clock.hpp"
#include "armap/timeserver/socketcan_transport.hpp"
#include "armap/timeserver/ts_codec.hpp"
#include "armap/timeserver/unix_can_transport.hpp"

namespace armap::daemon {

std::unique_ptr<timeserver::CanTransport> open_can_transport(const config::RigConfig& rig) {
  const config::TimeServerConfig& ts = rig.time_server;
  if (ts.transport == config::CanTransportKind::kUnix) {
    timeserver::UnixCanOptions o;
    o.local_address = ts.unix_address;
    o.peer_address = ts.unix_peer_address;
    o.interface_name = ts.can_interface;  // what can.log calls the bus
    return std::make_unique<timeserver::UnixCanTransport>(o);
  }
  timeserver::SocketCanOptions o;
  o.interface = ts.can_interface;
  o.ids = ts.ids;
  return std::make_unique<timeserver::SocketCanTransport>(o);
}

std::unique_ptr<camera::CameraBackend> open_camera_backend(const config::RigConfig& rig) {
  if (rig.camera.backend == config::CameraBackendKind::kDirectory) {
    return std::make_unique<camera::DirectoryCameraBackend>(rig.camera.directory);
  }
  return std::make_unique<camera::V4l2CameraBackend>(camera::v4l2_lens_options(rig.camera));
}

// The transport as the capture sequence sees it: every frame it sends also goes to the recorder,
// so can.log holds the host's triggers beside the time server's frames.
// It reaches the transport through the stage's pointer, so a transport reopened underneath it
// (reopen_if_gone) is the one used; while there is none, sends fail and nothing is received.
class TimeServerStage::LoggingTransport final : public timeserver::CanTransport {
 public:
  LoggingTransport(std::unique_ptr<timeserver::CanTransport>& inner, TimeServerStage& stage)
      : inner_(inner), stage_(stage), name_(stage.rig_.time_server.can_interface) {}
  timeserver::CanSendStatus send(const struct can_frame& frame) override {
    if (!inner_) {
      ++failed_.sends_failed;
      return timeserver::CanSendStatus::kFailed;
    }
    const timeserver::CanSendStatus status = inner_->send(frame);
    if (status == timeserver::CanSendStatus::kSent && stage_.recording_.load(std::memory_order_relaxed)) {
      const HostNs now = realtime_ns();
      const bool pushed = stage_.rings_.can_to_recorder.try_emplace_with([&](CanFrameItem& item) {
        item.host_ns = now;
        item.frame = frame;
        item.sent_by_host = true;
      });
      if (!pushed) bump(stage_.health_.time_server.recorder_drops);
    }
    return status;
  }
  std::size_t receive(std::span<timeserver::ReceivedCanFrame> out) override {
    return inner_ ? inner_->receive(out) : 0;
  }
  int poll_fd() const override { return inner_ ? inner_->poll_fd() : -1; }  // poll() skips a negative fd
  const timeserver::CanTransportStats& stats() const override { return inner_ ? inner_->stats() : failed_; }
  const std::string& interface_name() const override { return name_; }

 private:
  std::unique_ptr<timeserver::CanTransport>& inner_;
  TimeServerStage& stage_;
  std::string name_;
  timeserver::CanTransportStats failed_;  // sends refused while there is no transport
};

TimeServerStage::TimeServerStage(const config::RigConfig& rig, DaemonRings& rings, DaemonHealth& health,
                                 const std::atomic<bool>& recording)
    : rig_(rig),
      rings_(rings),
      health_(health),
      recording_(recording),
      transport_(open_can_transport(rig)),
      logging_transport_(std::make_unique<LoggingTransport>(transport_, *this)),
      camera_(open_camera_backend(rig)),
      resolver_(rig.time_server.imu_pulse_hz),
      capture_(std::make_unique<camera::CaptureSequence>(camera::capture_sequence_config(rig), *logging_transport_,
                                                         *camera_, resolver_)),
      last_frame_mono_ns_(monotonic_ns()) {}

TimeServerStage::~TimeServerStage() = default;

void TimeServerStage::handle(const timeserver::ReceivedCanFrame& f) {
  TimeServerHealth& h = health_.time_server;
  bump(h.frames);
  const auto push = [&](MonitoredRing<CanFrameItem>& ring) {
    return ring.try_emplace_with([&](CanFrameItem& item) {
      item.host_ns = f.host_ns;
      item.frame = f.frame;
      item.sent_by_host = false;
    });
  };
  if (!push(rings_.can_to_pipeline)) bump(h.pipeline_drops);
  if (recording_.load(std::memory_order_relaxed) && !push(rings_.can_to_recorder)) bump(h.recorder_drops);

  const timeserver::TsDecodeResult d = timeserver::decode_ts_frame(f.frame, rig_.time_server.ids);
  if (!d.ok()) {
    bump(h.decode_errors);
    return;
  }
  if (const auto* pps = std::get_if<timeserver::PpsEvent>(&d.message)) {
    bump(h.pps);
    h.last_pps_host_ns.store(static_cast<std::uint64_t>(f.host_ns), std::memory_order_relaxed);
    // Whole seconds skipped since the previous PPS are frames lost (a step back or a jump of
    // more than a minute is a restarted board, not loss).
    if (last_pps_tst_us_ != 0) {
      const double skipped = std::round(static_cast<double>(pps->tst_us - last_pps_tst_us_) * 1e-6) - 1.0;
      if (skipped >= 1.0 && skipped < 60.0) bump(h.lost_pps, static_cast<std::uint64_t>(skipped));
    }
    last_pps_tst_us_ = pps->tst_us;
    resolver_.on_pps(*pps, f.host_ns);
  } else if (const auto* pulse = std::get_if<timeserver::ImuPulseEvent>(&d.message)) {
    bump(h.pulses);
    h.last_pulse_host_ns.store(static_cast<std::uint64_t>(f.host_ns), std::memory_order_relaxed);
    // The sequence wraps at 2^32: unsigned difference. More than 10 s of pulses skipped is a
    // restarted board, not loss.
    if (have_pulse_seq_) {
      const std::uint32_t skipped = pulse->sequence - last_pulse_seq_ - 1U;
      if (skipped > 0 && skipped < 1000) bump(h.lost_pulses, skipped);
    }
    have_pulse_seq_ = true;
    last_pulse_seq_ = pulse->sequence;
    resolver_.on_imu_pulse(*pulse, f.host_ns);
  } else if (const auto* fired = std::get_if<timeserver::CamFiredEvent>(&d.message)) {
    capture_->on_cam_fired(*fired, f.host_ns, monotonic_ns());
    h.stray_fired.store(capture_->stats().stray_fired, std::memory_order_relaxed);
  } else if (const auto* status = std::get_if<timeserver::StatusEvent>(&d.message)) {
    h.status_flags.store(status->flags, std::memory_order_relaxed);
    h.satellites.store(status->satellites, std::memory_order_relaxed);
  }
}

void TimeServerStage::serve_capture_requests() {
  while (CaptureRequestItem* request = rings_.capture_requests.front()) {
    const std::uint64_t id = request->request_id;
    rings_.capture_requests.pop();
    std::string why;
    if (capture_->request(monotonic_ns(), &why)) {
      capture_request_id_ = id;
      continue;
    }
    // Refused (another capture runs): answered at once, nothing recorded.
    CaptureOutcome refused;
    refused.request_id = id;
    refused.result.event.status = CaptureStatus::kTimeout;
    refused.result.why = "refused: " + why;
    if (!rings_.captures_to_dds.try_push(std::move(refused))) {
      rings_.time_server_notices.post(NoticeLevel::kWarning, "capture answer lost: the DDS thread is behind");
    }
  }
}

void TimeServerStage::finish_capture() {
  std::optional<camera::CaptureResult> result = capture_->take_result();
  if (!result) return;
  if (result->event.status == CaptureStatus::kOk) {
    bump(health_.time_server.captures_ok);
  } else {
    bump(health_.time_server.captures_failed);
  }
  auto outcome = std::make_unique<CaptureOutcome>();
  outcome->request_id = capture_request_id_.value_or(0);
  outcome->result = std::move(*result);
  capture_request_id_.reset();
  CaptureOutcome answer;
  answer.request_id = outcome->request_id;
  answer.result.event = outcome->result.event;
  answer.result.requested_mask = outcome->result.requested_mask;
  answer.result.why = outcome->result.why;
  for (std::size_t k = 0; k < answer.result.lenses.size(); ++k) {
    answer.result.lenses[k].ok = outcome->result.lenses[k].ok;
    answer.result.lenses[k].why = outcome->result.lenses[k].why;
  }
  if (!recording_.load(std::memory_order_relaxed)) {
    answer.result.why += answer.result.why.empty() ? "not recorded: no session" : "; not recorded: no session";
  } else if (!rings_.captures_to_recorder.try_push(std::move(outcome))) {
    answer.result.why += "; not recorded: the recorder is behind";
  }
  if (!rings_.captures_to_dds.try_push(std::move(answer))) {
    rings_.time_server_notices.post(NoticeLevel::kWarning, "capture answer lost: the DDS thread is behind");
  }
}

void TimeServerStage::reopen_if_gone(HostNs now_mono) {
  if (static_cast<double>(now_mono - last_frame_mono_ns_) * 1e-9 < kReopenAfterSilentS) return;
  last_frame_mono_ns_ = now_mono;  // the next attempt no sooner than the same wait
  // A frame that arrived since the last read is not left in the socket being closed.
  bool any = false;
  for (std::size_t n; (n = logging_transport_->receive(frames_)) > 0; any = true) {
    for (std::size_t i = 0; i < n; ++i) handle(frames_[i]);
  }
  if (any) return;
  const std::string& name = rig_.time_server.can_interface;
  if (transport_) closed_transport_errors_ += transport_->stats().receive_errors + transport_->stats().sends_failed;
  transport_.reset();  // first: a UNIX socket's name must be free before it binds again
  try {
    transport_ = open_can_transport(rig_);
  } catch (const std::exception& e) {
    if (!reopen_failing_) {
      rings_.time_server_notices.post(NoticeLevel::kError, "CAN transport %s: silent for %.1f s and cannot be opened "
                                      "again (%s); retrying every %.1f s", name.c_str(), kReopenAfterSilentS, e.what(),
                                      kReopenAfterSilentS);
      reopen_failing_ = true;
    }
    return;
  }
  bump(health_.time_server.transport_reopens);
  // Said when frames had come since the last reopen (the transport went quiet after working) or it
  // could not be opened: a bus that stays quiet (board off: TIME_SERVER_SILENT on the pad) is
  // reopened every second without a line each time.
  const std::uint64_t frames = read(health_.time_server.frames);
  if (frames > frames_at_last_reopen_ || reopen_failing_) {
    rings_.time_server_notices.post(NoticeLevel::kWarning, "CAN transport %s: %s: closed and opened again",
                                    name.c_str(), reopen_failing_ ? "could be opened again" : "no frame for 1 s");
  }
  reopen_failing_ = false;
  frames_at_last_reopen_ = frames;
}

void TimeServerStage::run(const std::atomic<bool>& stop) {
  std::vector<pollfd> fds;
  while (!stop.load(std::memory_order_relaxed)) {
    bump(health_.time_server.heartbeat);
    fds.clear();
    fds.push_back({logging_transport_->poll_fd(), POLLIN, 0});
    for (int fd : capture_->poll_fds()) fds.push_back({fd, POLLIN, 0});
    int timeout_ms = 20;  // capture requests arrive through a ring, not an fd: looked at this often
    if (const auto deadline = capture_->deadline_mono_ns()) {
      const HostNs left = *deadline - monotonic_ns();
      timeout_ms = static_cast<int>(std::clamp<HostNs>(left / 1'000'000 + 1, 0, timeout_ms));
    }
    ::poll(fds.data(), fds.size(), timeout_ms);
    for (std::size_t n; (n = logging_transport_->receive(frames_)) > 0;) {
      for (std::size_t i = 0; i < n; ++i) handle(frames_[i]);
      last_frame_mono_ns_ = monotonic_ns();
    }
    reopen_if_gone(monotonic_ns());
    const timeserver::CanTransportStats& s = logging_transport_->stats();
    const std::uint64_t errors = closed_transport_errors_ + s.receive_errors + s.sends_failed;
    if (errors != last_transport_errors_) {
      health_.time_server.transport_errors.store(errors, std::memory_order_relaxed);
      rings_.time_server_notices.post(NoticeLevel::kWarning, "CAN transport %s: error (errno %d)",
                                      logging_transport_->interface_name().c_str(), s.last_errno);
      last_transport_errors_ = errors;
    }
    serve_capture_requests();
    capture_->poll(monotonic_ns());
    finish_capture();
  }
}

}  // namespace armap::daemon
