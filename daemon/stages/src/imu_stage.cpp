#include "armap/daemon/imu_stage.hpp"

#include <algorithm>
#include <cstring>

#include "armap/daemon/host_clock.hpp"
#include "armap/xsens/session_config.hpp"

namespace armap::daemon {

ImuStage::ImuStage(const config::RigConfig& rig, DaemonRings& rings, DaemonHealth& health,
                   const std::atomic<bool>& recording)
    : rings_(rings), health_(health), recording_(recording) {
  xsens::Mti3SessionCallbacks callbacks;
  callbacks.on_raw = [this](std::span<const std::uint8_t> bytes, HostNs) { on_raw(bytes); };
  callbacks.on_sample = [this](const ImuSample& s, const xsens::Mtdata2Values&) { on_sample(s); };
  callbacks.on_event = [this](const xsens::SessionEvent& e) { on_event(e); };
  session_ = std::make_unique<xsens::Mti3Session>(xsens::session_config_from_rig(rig.imu), std::move(callbacks));
}

void ImuStage::on_raw(std::span<const std::uint8_t> bytes) {
  bump(health_.imu.bytes, bytes.size());
  if (!recording_.load(std::memory_order_relaxed)) return;
  // The session hands over what one read() returned (at most its 4 KiB buffer); split anyway so
  // a larger read can never overrun a slot.
  const HostNs now = realtime_ns();
  while (!bytes.empty()) {
    const std::size_t n = std::min(bytes.size(), ImuBytesItem::kCapacity);
    const bool pushed = rings_.imu_to_recorder.try_emplace_with([&](ImuBytesItem& item) {
      item.host_ns = now;
      item.size = static_cast<std::uint16_t>(n);
      std::memcpy(item.bytes.data(), bytes.data(), n);
    });
    if (!pushed) bump(health_.imu.recorder_drops);
    bytes = bytes.subspan(n);
  }
}

void ImuStage::on_sample(const ImuSample& sample) {
  bump(health_.imu.samples);
  // Realtime, like the CAN frames' kernel stamps: the pipeline pairs samples to pulses by it.
  const HostNs now = realtime_ns();
  health_.imu.last_sample_host_ns.store(static_cast<std::uint64_t>(now), std::memory_order_relaxed);
  const bool pushed = rings_.imu_to_pipeline.try_emplace_with([&](ImuSampleItem& item) {
    item.host_ns = now;
    item.sample = sample;
  });
  if (!pushed) bump(health_.imu.pipeline_drops);
}

void ImuStage::on_event(const xsens::SessionEvent& e) {
  using xsens::SessionEventKind;
  using xsens::SessionState;
  NoticeLevel level = NoticeLevel::kInfo;
  switch (e.kind) {
    case SessionEventKind::kStateChanged: {
      const ImuLinkState s = e.to == SessionState::kMeasuring     ? ImuLinkState::kMeasuring
                             : e.to == SessionState::kConfiguring ? ImuLinkState::kConfiguring
                                                                  : ImuLinkState::kGone;
      health_.imu.state.store(static_cast<int>(s), std::memory_order_relaxed);
      if (e.from == SessionState::kConfiguring && e.to == SessionState::kClosed) bump(health_.imu.configure_failures);
      break;
    }
    case SessionEventKind::kCommandTimeout:
    case SessionEventKind::kCommandFailed:
    case SessionEventKind::kDeviceError:
    case SessionEventKind::kConfigMismatch:
    case SessionEventKind::kDisconnected:
    case SessionEventKind::kNoData:
    case SessionEventKind::kBadMessage:
    case SessionEventKind::kOpenFailed:
      level = NoticeLevel::kWarning;
      break;
    case SessionEventKind::kDeviceInfo:
    case SessionEventKind::kWakeUp:
    case SessionEventKind::kDataResumed:
      break;
  }
  if (e.kind == SessionEventKind::kWakeUp) bump(health_.imu.wake_ups);
  if (e.kind == SessionEventKind::kNoData) health_.imu.state.store(static_cast<int>(ImuLinkState::kGone));
  if (e.kind == SessionEventKind::kDataResumed) health_.imu.state.store(static_cast<int>(ImuLinkState::kMeasuring));
  const std::string_view kind = xsens::session_event_kind_name(e.kind);
  rings_.imu_notices.post(level, "IMU: %.*s: %s", static_cast<int>(kind.size()), kind.data(), e.text.c_str());
}

void ImuStage::run(const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    bump(health_.imu.heartbeat);
    session_->run_once(std::chrono::milliseconds(50));
    const xsens::SessionStats& st = session_->stats();
    health_.imu.garbage_bytes.store(st.framer_garbage_bytes, std::memory_order_relaxed);
    health_.imu.bad_checksums.store(st.framer_bad_checksums, std::memory_order_relaxed);
    health_.imu.disconnects.store(st.disconnects, std::memory_order_relaxed);
  }
}

}  // namespace armap::daemon
