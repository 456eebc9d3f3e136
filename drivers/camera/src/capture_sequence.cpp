#include "armap/camera/capture_sequence.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "armap/timeserver/ts_codec.hpp"

namespace armap::camera {
namespace {

constexpr HostNs kNsPerMs = 1'000'000;

std::string hex_mask(std::uint8_t mask) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", mask);
  return buf;
}

void append_reason(std::string& all, const std::string& one) {
  if (one.empty()) return;
  if (!all.empty()) all += "; ";
  all += one;
}

}  // namespace

const char* to_string(CapturePhase phase) {
  switch (phase) {
    case CapturePhase::kIdle:
      return "idle";
    case CapturePhase::kAwaitingFired:
      return "awaiting TS_CAM_FIRED";
    case CapturePhase::kFetching:
      return "fetching images";
    case CapturePhase::kResultReady:
      return "result not taken";
  }
  return "?";
}

CaptureSequenceConfig capture_sequence_config(const config::RigConfig& rig) {
  CaptureSequenceConfig c;
  c.ids = rig.time_server.ids;
  c.cam_fire_timeout_ms = rig.time_server.cam_fire_timeout_ms;
  c.capture_timeout_ms = rig.camera.capture_timeout_ms;
  const std::size_t lenses = std::min<std::size_t>(rig.camera.lenses.size(), kLensCount);
  c.lens_mask = static_cast<std::uint8_t>((1u << lenses) - 1u);
  return c;
}

CaptureSequence::CaptureSequence(const CaptureSequenceConfig& config, timeserver::CanTransport& transport,
                                 CameraBackend& backend, const timeserver::PpsOffsetResolver& resolver)
    : config_(config),
      transport_(transport),
      backend_(backend),
      resolver_(resolver),
      next_capture_id_(config.first_capture_id) {}

std::optional<std::uint32_t> CaptureSequence::request(HostNs now_mono_ns, std::string* why) {
  if (phase_ != CapturePhase::kIdle) {
    ++stats_.refused_busy;
    if (why) *why = "capture " + std::to_string(capture_id_) + " is not done (" + to_string(phase_) + ")";
    return std::nullopt;
  }
  ++stats_.requests;
  capture_id_ = next_capture_id_++;
  trigger_mono_ns_ = now_mono_ns;
  have_fired_ = false;
  fired_mono_ns_ = 0;
  fired_frame_host_ns_ = 0;
  fired_ = {};
  tst_us_.reset();
  fetch_ = LensFetch{};
  result_ = CaptureResult{};
  phase_ = CapturePhase::kAwaitingFired;
  // The u8 on the wire is the low byte of the capture id (capture_event.hpp).
  const timeserver::CamTriggerCommand trigger{static_cast<std::uint8_t>(capture_id_ & 0xFF), config_.lens_mask};
  const timeserver::CanSendStatus sent = transport_.send(timeserver::encode_ts_frame(trigger, config_.ids));
  if (sent != timeserver::CanSendStatus::kSent) {
    const int e = transport_.stats().last_errno;
    finish(now_mono_ns, CaptureStatus::kTimeout,
           std::string("HOST_CAM_TRIGGER not sent on ") + transport_.interface_name() + ": " +
               timeserver::to_string(sent) + (e != 0 ? std::string(" (") + std::strerror(e) + ")" : ""));
  }
  return capture_id_;
}

void CaptureSequence::on_cam_fired(const timeserver::CamFiredEvent& fired, HostNs frame_host_ns, HostNs now_mono_ns) {
  poll(now_mono_ns);  // a timeout that fell before this frame was handed over comes first
  if (phase_ != CapturePhase::kAwaitingFired || fired.capture_id != static_cast<std::uint8_t>(capture_id_ & 0xFF)) {
    ++stats_.stray_fired;
    return;
  }
  fired_ = fired;
  have_fired_ = true;
  fired_mono_ns_ = now_mono_ns;
  fired_frame_host_ns_ = frame_host_ns;
  tst_us_ = resolver_.resolve(fired.us_since_pps, frame_host_ns);
  phase_ = CapturePhase::kFetching;
  backend_.begin(capture_id_, static_cast<std::uint8_t>(fired.lens_mask & config_.lens_mask), trigger_mono_ns_, fetch_);
  poll(now_mono_ns);
}

void CaptureSequence::poll(HostNs now_mono_ns) {
  if (phase_ == CapturePhase::kAwaitingFired) {
    if (now_mono_ns - trigger_mono_ns_ > config_.cam_fire_timeout_ms * kNsPerMs) {
      finish(now_mono_ns, CaptureStatus::kTimeout,
             "no TS_CAM_FIRED for capture " + std::to_string(capture_id_) + " within " +
                 std::to_string(config_.cam_fire_timeout_ms) + " ms");
    }
    return;
  }
  if (phase_ != CapturePhase::kFetching) return;
  // A PPS that arrives after the fired frame can still date it (tst_from_us_since_pps works both ways).
  if (!tst_us_) tst_us_ = resolver_.resolve(fired_.us_since_pps, fired_frame_host_ns_);
  if (fetch_.pending()) backend_.poll(fetch_, now_mono_ns);
  if (fetch_.pending() && now_mono_ns - fired_mono_ns_ > config_.capture_timeout_ms * kNsPerMs) {
    backend_.cancel();
    fetch_.fail_pending("no image from the " + std::string(backend_.name()) + " backend within " +
                        std::to_string(config_.capture_timeout_ms) + " ms");
  }
  if (!fetch_.pending()) finish(now_mono_ns, CaptureStatus::kOk, "");
}

void CaptureSequence::finish(HostNs now_mono_ns, CaptureStatus status, const std::string& why) {
  CaptureResult& r = result_;
  r.event.capture_id = capture_id_;
  r.requested_mask = config_.lens_mask;
  r.trigger_mono_ns = trigger_mono_ns_;
  r.fired_mono_ns = fired_mono_ns_;
  r.done_mono_ns = now_mono_ns;
  r.why.clear();
  append_reason(r.why, why);
  const bool fired = have_fired_;
  r.event.lens_mask = fired ? fired_.lens_mask : 0;
  r.event.tst_us = tst_us_.value_or(0);
  bool all_ok = true;
  for (int k = 0; k < kLensCount; ++k) {
    if (((config_.lens_mask >> k) & 1) == 0) continue;
    LensResult& lens = r.lenses[static_cast<std::size_t>(k)];
    LensSlot& slot = fetch_.lenses[static_cast<std::size_t>(k)];
    if (!fired) {
      lens.why = "not fired";
    } else if (((fired_.lens_mask >> k) & 1) == 0) {
      lens.why =
          "lens " + std::to_string(k) + " did not fire (TS_CAM_FIRED lens mask " + hex_mask(fired_.lens_mask) + ")";
    } else if (slot.state == LensState::kDone) {
      lens.ok = true;
      lens.image = std::move(slot.image);
      r.event.files.push_back(lens_image_path(capture_id_, k, lens.image.format));
    } else {
      lens.why = "lens " + std::to_string(k) + ": " + (slot.why.empty() ? "no image" : slot.why);
    }
    if (!lens.ok) {
      all_ok = false;
      if (fired) append_reason(r.why, lens.why);
    }
  }
  if (status != CaptureStatus::kTimeout && fired && !tst_us_) {
    // Images without a shutter time cannot be placed; the pad hears "timeout" (waiting for time).
    status = CaptureStatus::kTimeout;
    append_reason(r.why, "no TS_PPS received: the shot of capture " + std::to_string(capture_id_) + " cannot be dated");
  }
  if (status != CaptureStatus::kTimeout) status = all_ok ? CaptureStatus::kOk : CaptureStatus::kLensFailed;
  r.event.status = status;
  switch (status) {
    case CaptureStatus::kOk:
      ++stats_.ok;
      break;
    case CaptureStatus::kLensFailed:
      ++stats_.lens_failed;
      break;
    case CaptureStatus::kTimeout:
      ++stats_.timeouts;
      break;
    case CaptureStatus::kNoImages:
    case CaptureStatus::kUnknown:
      break;  // not produced here: the camera either stores images or says which lens failed
  }
  if (fetch_.pending()) backend_.cancel();
  phase_ = CapturePhase::kResultReady;
}

std::optional<CaptureResult> CaptureSequence::take_result() {
  if (phase_ != CapturePhase::kResultReady) return std::nullopt;
  phase_ = CapturePhase::kIdle;
  return std::move(result_);
}

std::optional<HostNs> CaptureSequence::deadline_mono_ns() const {
  if (phase_ == CapturePhase::kAwaitingFired) return trigger_mono_ns_ + config_.cam_fire_timeout_ms * kNsPerMs;
  if (phase_ == CapturePhase::kFetching) return fired_mono_ns_ + config_.capture_timeout_ms * kNsPerMs;
  return std::nullopt;
}

}  // namespace armap::camera
