#include "armap/daemon/dds_stage.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

#include "armap/daemon/dds/dds_bridge.hpp"
#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/security_monitor.hpp"
#include "armap/daemon/host_clock.hpp"
#include "armap/io/tum.hpp"
#include "armap/odometry/odometry_result.hpp"

namespace armap::daemon {
namespace {

// A capture's pose needs the sweep after its shutter: ~0.1-0.2 s. Past this the answer goes out
// without a pose rather than never.
constexpr HostNs kCapturePoseWaitNs = 2'000'000'000;

armap_msg_LidarSync to_message(LidarSyncState s, double silent_s) {
  if (silent_s < 0 || silent_s > kLidarSilentS) return armap_msg_LIDAR_SILENT;
  switch (s) {
    case LidarSyncState::kSynced:
      return armap_msg_LIDAR_SYNCED;
    case LidarSyncState::kUnsynced:
      return armap_msg_LIDAR_UNSYNCED;
    case LidarSyncState::kUnknown:
      break;
  }
  return armap_msg_LIDAR_SYNC_UNKNOWN;
}

armap_msg_ImuState to_message(ImuLinkState s, std::uint64_t failures) {
  switch (s) {
    case ImuLinkState::kMeasuring:
      return armap_msg_IMU_MEASURING;
    case ImuLinkState::kConfiguring:
    case ImuLinkState::kOpening:
      return failures > 0 ? armap_msg_IMU_RETRYING : armap_msg_IMU_CONFIGURING;
    case ImuLinkState::kGone:
      break;
  }
  return armap_msg_IMU_GONE;
}

armap_msg_SessionState to_message(RecorderState s) {
  switch (s) {
    case RecorderState::kRecording:
      return armap_msg_SESSION_RECORDING;
    case RecorderState::kStopping:
      return armap_msg_SESSION_STOPPING;
    case RecorderState::kError:
      return armap_msg_SESSION_ERROR;
    case RecorderState::kIdle:
      break;
  }
  return armap_msg_SESSION_IDLE;
}

armap_msg_GuidanceFlag to_message(GuidanceFlag f) {
  switch (f) {
    case GuidanceFlag::kWalkingTooFast:
      return armap_msg_GUIDANCE_WALKING_TOO_FAST;
    case GuidanceFlag::kLidarSilent:
      return armap_msg_GUIDANCE_LIDAR_SILENT;
    case GuidanceFlag::kLidarUnsynced:
      return armap_msg_GUIDANCE_LIDAR_UNSYNCED;
    case GuidanceFlag::kImuGone:
      return armap_msg_GUIDANCE_IMU_GONE;
    case GuidanceFlag::kDegenerateStretch:
      return armap_msg_GUIDANCE_DEGENERATE_STRETCH;
    case GuidanceFlag::kNotCoveredByTilted:
      return armap_msg_GUIDANCE_NOT_COVERED_BY_TILTED;
    case GuidanceFlag::kDiskLow:
      return armap_msg_GUIDANCE_DISK_LOW;
    case GuidanceFlag::kDiskTooSlow:
      return armap_msg_GUIDANCE_DISK_TOO_SLOW;
    case GuidanceFlag::kTimeServerSilent:
      return armap_msg_GUIDANCE_TIME_SERVER_SILENT;
    case GuidanceFlag::kLidarPackets:
      return armap_msg_GUIDANCE_LIDAR_PACKETS;
    case GuidanceFlag::kImuLineErrors:
      return armap_msg_GUIDANCE_IMU_LINE_ERRORS;
    case GuidanceFlag::kTimeFramesLost:
      return armap_msg_GUIDANCE_TIME_FRAMES_LOST;
    case GuidanceFlag::kCaptureFailed:
      return armap_msg_GUIDANCE_CAPTURE_FAILED;
    case GuidanceFlag::kDrops:
      break;
  }
  return armap_msg_GUIDANCE_DROPS;
}

armap_msg_PoseHealth pose_health(const PoseItem& p) {
  if (p.health == static_cast<std::uint8_t>(odometry::Health::kLost)) return armap_msg_POSE_LOST;
  if ((p.flags & odometry::kFlagDegenerate) != 0) return armap_msg_POSE_DEGENERATE;
  if ((p.flags & odometry::kFlagNoImu) != 0 && p.health != static_cast<std::uint8_t>(odometry::Health::kTracking)) {
    return armap_msg_POSE_PRIOR_ONLY;
  }
  return armap_msg_POSE_OK;
}

}  // namespace

DdsStage::DdsStage(const config::RigConfig& rig, DdsStageOptions options, DaemonRings& rings, DaemonHealth& health,
                   SessionControl& session)
    : rig_(rig), options_(std::move(options)), rings_(rings), health_(health), session_(session) {
  if (options_.enabled) {
    const std::optional<dds::SecurityFiles> security = dds::security_files_in(rig.daemon.dds_security);
    if (security) dds::SecurityMonitor::instance().install();  // before the participant: its first refusals count
    bridge_ = std::make_unique<dds::DdsBridge>(static_cast<std::uint32_t>(rig.daemon.dds_domain_id),
                                               rig.daemon.dds_interface, rig.rig_name, security);
  }
  if (!options_.pose_log.empty()) {
    // Often inside the --record folder, which the recorder creates a moment later.
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(options_.pose_log).parent_path(), ec);
    pose_log_ = std::make_unique<io::TumWriter>(options_.pose_log);  // IoError naming the file
  }
  started_ns_ = realtime_ns();
}

DdsStage::~DdsStage() = default;

void DdsStage::log_pose(const PoseItem& p) {
  if (p.tst_us <= last_logged_pose_tst_us_) {
    // TUM readers (evo, armap-eval) need increasing times: a pose not after the last one logged
    // (a lidar's clock restamped while it resyncs) stays out of the file, said once.
    if (poses_not_logged_++ == 0) {
      rings_.dds_notices.post(NoticeLevel::kWarning,
                              "pose log: a pose at TST %.6f s is not after the last logged (%.6f s): left out of %s "
                              "(the file's times must increase); further ones are counted at the end",
                              static_cast<double>(p.tst_us) * 1e-6,
                              static_cast<double>(last_logged_pose_tst_us_) * 1e-6, options_.pose_log.c_str());
    }
    return;
  }
  pose_log_->write({static_cast<double>(p.tst_us) * 1e-6, Pose3d(p.orientation, p.position)});
  pose_log_->flush();
  last_logged_pose_tst_us_ = p.tst_us;
}

void DdsStage::take_poses() {
  while (PoseItem* p = rings_.poses.front()) {
    poses_.add(*p);
    if (pose_log_) log_pose(*p);
    if (bridge_) {
      auto m = bridge_->new_pose();
      armap_msg_PoseSample& s = m.get();
      s.sweep = p->sweep;
      s.tst_us = p->tst_us;
      for (int i = 0; i < 3; ++i) s.position[i] = p->position[i];
      s.orientation[0] = p->orientation.x();
      s.orientation[1] = p->orientation.y();
      s.orientation[2] = p->orientation.z();
      s.orientation[3] = p->orientation.w();
      s.health = pose_health(*p);
      s.latency_ms = static_cast<float>(static_cast<double>(p->done_host_ns - p->last_packet_host_ns) * 1e-6);
      bridge_->publish_pose(s);
    }
    // Measured as the pose leaves: after the pose log and the DDS write.
    const HostNs now = realtime_ns();
    receive_to_pose_.add(static_cast<double>(now - p->last_packet_host_ns) * 1e-6);
    if (p->measured_host_ns != 0) measured_to_pose_.add(static_cast<double>(now - p->measured_host_ns) * 1e-6);
    rings_.poses.pop();
  }
}

void DdsStage::wake() {
  if (bridge_) bridge_->wake();
}

std::string DdsStage::latency_summary() const {
  if (receive_to_pose_.count() == 0) return "pose latency: no poses";
  return "pose latency " + receive_to_pose_.describe() + " over " + std::to_string(receive_to_pose_.count()) +
         " sweeps; from the last point's measurement (host-TST model) " + measured_to_pose_.describe();
}

void DdsStage::take_previews() {
  while (PreviewItem* p = rings_.previews.front()) {
    if (bridge_) {
      auto m = bridge_->new_preview();
      armap_msg_MapPreview& s = m.get();
      s.seq = ++preview_seq_;
      s.tst_us = p->tst_us;
      const auto xyz = dds::resize_sequence(s.xyz, 3U * p->count, armap_msg_kMaxPreviewFloats);
      std::copy_n(p->xyz.data(), xyz.size(), xyz.data());
      bridge_->publish_preview(s);
    }
    rings_.previews.pop();
  }
}

void DdsStage::answer(const dds::CommandResultData& result) {
  if (bridge_ && result.request_id != 0) bridge_->publish_result(result);
}

void DdsStage::handle(const dds::CommandRequest& request) {
  dds::CommandResultData result;
  result.request_id = request.request_id;
  result.kind = request.kind;
  switch (request.kind) {
    case dds::CommandKind::kStartSession:
      session_.request({SessionRequest::Kind::kStart, request.request_id, request.argument, ""});
      return;  // answered by the recorder
    case dds::CommandKind::kStopSession:
      session_.request({SessionRequest::Kind::kStop, request.request_id, "", ""});
      return;
    case dds::CommandKind::kCapture: {
      const auto state = static_cast<RecorderState>(health_.recorder.state.load());
      if (state != RecorderState::kRecording) {
        result.reason = "refused: not recording (start a session first)";
        answer(result);
        return;
      }
      if (!rings_.capture_requests.try_push(CaptureRequestItem{request.request_id})) {
        result.reason = "refused: captures are queued faster than the camera takes them";
        answer(result);
      }
      return;
    }
  }
}

void DdsStage::take_commands() {
  if (!bridge_) return;
  std::vector<dds::CommandRequest> requests;
  bridge_->take_commands(requests);
  for (const dds::CommandRequest& r : requests) handle(r);
}

void DdsStage::take_session_answers() {
  while (auto a = session_.take_answer()) {
    dds::CommandResultData result;
    result.request_id = a->request_id;
    result.kind = a->kind == SessionRequest::Kind::kStart ? dds::CommandKind::kStartSession
                                                          : dds::CommandKind::kStopSession;
    result.ok = a->ok;
    result.reason = a->reason;
    result.bundle_path = a->bundle_dir;
    answer(result);
  }
}

namespace {

// "capture 4: lens 2: no image ..." for a capture that failed, in whole or in a lens; empty when it
// succeeded with every lens it asked for. The sequence's own sentence when it wrote one (it names
// the lenses), else each failed lens with its reason.
std::string capture_failure_text(const camera::CaptureResult& r) {
  std::string lenses;
  for (std::size_t k = 0; k < r.lenses.size(); ++k) {
    if (((r.requested_mask >> k) & 1U) == 0 || r.lenses[k].ok) continue;
    lenses += (lenses.empty() ? "" : "; ") + std::string("lens ") + std::to_string(k) + ": " + r.lenses[k].why;
  }
  if (r.event.status == CaptureStatus::kOk && lenses.empty()) return {};
  const std::string why = !r.why.empty() ? r.why : !lenses.empty() ? lenses : std::string(to_string(r.event.status));
  return "capture " + std::to_string(r.event.capture_id) + ": " + why;
}

}  // namespace

void DdsStage::answer_capture(const PendingCapture& pending, const std::optional<Pose3d>& pose) {
  const camera::CaptureResult& r = pending.outcome.result;
  dds::CommandResultData result;
  result.request_id = pending.outcome.request_id;
  result.kind = dds::CommandKind::kCapture;
  result.ok = r.event.status == CaptureStatus::kOk && r.why.find("not recorded") == std::string::npos;
  result.reason = r.why.empty() ? std::string(to_string(r.event.status)) : r.why;
  result.capture.capture_id = r.event.capture_id;
  result.capture.tst_us = r.event.tst_us;
  if (pose) {
    for (int i = 0; i < 3; ++i) result.capture.position[static_cast<std::size_t>(i)] = pose->translation()[i];
    const Eigen::Quaterniond& q = pose->rotation();
    result.capture.orientation = {q.x(), q.y(), q.z(), q.w()};
  } else if (r.event.capture_id != 0) {
    result.reason += result.reason.empty() ? "no pose at its TST" : "; no pose at its TST";
  }
  for (std::size_t k = 0; k < r.lenses.size(); ++k) {
    if (((r.requested_mask >> k) & 1U) == 0) continue;
    result.capture.lenses.push_back({static_cast<std::uint8_t>(k), r.lenses[k].ok, r.lenses[k].why});
  }
  result.bundle_path = health_.recorder.bundle_dir();
  answer(result);
}

void DdsStage::take_capture_outcomes(HostNs now) {
  while (CaptureOutcome* c = rings_.captures_to_dds.front()) {
    capture_failure_ = capture_failure_text(c->result);
    capture_failure_ns_ = now;
    pending_captures_.push_back({std::move(*c), now});
    rings_.captures_to_dds.pop();
  }
  while (!pending_captures_.empty()) {
    const PendingCapture& p = pending_captures_.front();
    const bool dated = p.outcome.result.event.tst_us != 0;
    const std::optional<Pose3d> pose = dated ? poses_.at(p.outcome.result.event.tst_us) : std::nullopt;
    if (!pose && dated && now - p.received_ns < kCapturePoseWaitNs) break;  // the next sweep will tell
    answer_capture(p, pose);
    pending_captures_.pop_front();
  }
}

void DdsStage::publish_state(HostNs now) {
  // The counters are read now: a clock read at the loop's start would make rates and ages a few
  // ms off.
  now = std::max(now, realtime_ns());
  HealthSnapshot s = take_snapshot(health_, rig_, now, started_ns_, previous_ ? &*previous_ : nullptr);
  // The recorder updates its backlog between writes; blocked in an fsync on a slow disk it cannot,
  // so the rings' fill is read here too: DISK_TOO_SLOW the moment they pass half full.
  const double live_backlog = static_cast<double>(recorder_backlog_permille(rings_)) / 1000.0;
  s.backlog_fraction = std::max(s.backlog_fraction, live_backlog);
  if (s.recorder == RecorderState::kRecording && live_backlog > 0.5) s.disk_slow = true;
  if (!capture_failure_.empty()) {
    s.capture_failure = capture_failure_;
    s.capture_failure_age_s = static_cast<double>(now - capture_failure_ns_) * 1e-9;
  }
  std::vector<GuidanceItem> guidance = guidance_.update(s, previous_ ? &*previous_ : nullptr, rig_.daemon.min_free_disk_mb);
  std::vector<GuidanceFlag> flags;
  for (const GuidanceItem& g : guidance) flags.push_back(g.flag);
  // Periodic, and at once when the set of flags changes ("published the moment it holds").
  const bool due = now >= next_state_ns_ || flags != published_flags_;
  if (!due) return;
  next_state_ns_ = now + static_cast<HostNs>(1e9 / rig_.daemon.status_rate_hz);
  published_flags_ = flags;
  previous_ = s;
  if (!bridge_) return;

  auto m = bridge_->new_state();
  armap_msg_DaemonState& d = m.get();
  d.seq = ++state_seq_;
  d.host_time_ns = now;
  d.session = to_message(s.recorder);
  dds::set_text(d.bundle_path, s.bundle_dir);
  d.recording_bytes = s.recording_bytes;
  d.recording_duration_s = s.recording_s;
  d.disk_free_bytes = s.free_bytes;
  const auto lidars = dds::resize_sequence(d.lidars, s.lidars.size(), armap_msg_kMaxLidars);
  for (std::size_t i = 0; i < s.lidars.size(); ++i) {
    const LidarSnapshot& l = s.lidars[i];
    armap_msg_LidarHealth& o = lidars[i];
    dds::set_text(o.id, l.id);
    o.packets_per_s = static_cast<float>(l.packets_per_s);
    o.datagrams_received = l.datagrams;
    o.drops.kernel = l.kernel_drops;
    o.drops.pipeline = l.pipeline_drops;  // the receive thread found the pipeline's ring full
    o.drops.recorder = l.recorder_drops;
    o.sync = to_message(l.sync, l.silent_s);
    o.lost_packets = l.lost_packets;
  }
  d.imu.state = to_message(s.imu_state, s.imu_configure_failures);
  d.imu.samples_per_s = static_cast<float>(s.imu_samples_per_s);
  d.imu.garbage_bytes = s.imu_garbage_bytes;
  d.imu.stamp_uncertainty_us = static_cast<float>(s.imu_stamp_uncertainty_us);
  d.time_sync.pps_seen = s.pps_seen && s.pps_silent_s >= 0 && s.pps_silent_s < 2.0;
  d.time_sync.holdover = s.holdover;
  d.time_sync.gnss_locked = s.gnss_locked;
  d.time_sync.satellites = static_cast<std::uint8_t>(std::clamp(s.satellites, 0, 255));
  d.time_sync.pulses_per_s = static_cast<float>(s.pulses_per_s);
  d.time_sync.lost_pulse_frames = s.imu_unpaired;
  d.camera.ready = s.camera_ready;
  d.camera.captures_ok = static_cast<std::uint32_t>(s.captures_ok);
  d.camera.captures_failed = static_cast<std::uint32_t>(s.captures_failed);
  d.odometry.sweeps = s.sweeps;
  d.odometry.degenerate = s.degenerate;
  d.odometry.lost = s.lost;
  d.odometry.filter = s.sweeps == 0 ? armap_msg_FILTER_INITIALISING
                      : s.lost > (previous_ ? previous_->lost : 0) ? armap_msg_FILTER_LOST
                                                                    : armap_msg_FILTER_TRACKING;
  d.recorder.backlog_fraction = static_cast<float>(s.backlog_fraction);
  d.recorder.fsync_lag_ms = static_cast<float>(s.fsync_lag_ms);
  d.recorder.write_errors = s.write_errors;
  const auto entries = dds::resize_sequence(d.guidance, guidance.size(), armap_msg_kMaxGuidance);
  for (std::size_t i = 0; i < guidance.size(); ++i) {
    entries[i].flag = to_message(guidance[i].flag);
    dds::set_text(entries[i].reason, guidance[i].reason);
    entries[i].since_host_ns = guidance[i].since_host_ns;
  }
  bridge_->publish_state(d);
}

void DdsStage::run(const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    bump(heartbeat_);
    const HostNs now = realtime_ns();
    take_poses();
    take_previews();
    take_commands();
    take_session_answers();
    take_capture_outcomes(now);
    publish_state(now);
    if (!rig_.daemon.dds_security.empty()) log_security();
    // Poses come at 10 Hz and commands wake the wait: 10 ms keeps pose latency low at no cost.
    if (bridge_) {
      bridge_->wait_for_commands(std::chrono::milliseconds(10));
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  take_poses();
  take_session_answers();
  take_capture_outcomes(realtime_ns() + kCapturePoseWaitNs);
  publish_state(realtime_ns() + static_cast<HostNs>(1e9));
  if (pose_log_) pose_log_->sync();
  if (poses_not_logged_ > 0) {
    rings_.dds_notices.post(NoticeLevel::kWarning, "summary: %llu pose(s) left out of %s (not after the last logged)",
                            static_cast<unsigned long long>(poses_not_logged_), options_.pose_log.c_str());
  }
  if (!rig_.daemon.dds_security.empty()) {
    log_security();
    rings_.dds_notices.post(NoticeLevel::kInfo, "summary: DDS Security refused %llu participant(s)",
                            static_cast<unsigned long long>(dds::SecurityMonitor::instance().refused_participants()));
  }
}

// What the security monitor saw since the last call, into the log (from this thread, not Cyclone's).
void DdsStage::log_security() {
  std::vector<std::string> lines;
  dds::SecurityMonitor::instance().take_lines(lines);
  for (const std::string& line : lines) rings_.dds_notices.post(NoticeLevel::kWarning, "%s", line.c_str());
}

}  // namespace armap::daemon
