#include "armap/replay/replay_session.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>
#include <variant>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/replay/camera_timing.hpp"
#include "armap/replay/capture_stager.hpp"
#include "armap/replay/lidar_sender.hpp"
#include "armap/replay/replay_schedule.hpp"
#include "armap/replay/sent_log_files.hpp"
#include "armap/replay/time_server_end.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/timeserver/ts_codec.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"
#include "armap/xsens/emulator/mti3_emulator.hpp"
#include "armap/xsens/message_ids.hpp"
#include "time_server_queue.hpp"

namespace armap::replay {

namespace fs = std::filesystem;
using Clock = ReplayClock;
using xsens::emulator::EmulatorState;
using xsens::emulator::Mti3Emulator;

namespace {

constexpr auto kKeepGoingPeriod = std::chrono::milliseconds(50);
constexpr auto kProgressPeriod = std::chrono::milliseconds(100);
// A fifth of one 8-byte frame's time on the rig's 500 kbit/s bus: retrying no faster than the bus.
constexpr auto kCanRetryPause = std::chrono::microseconds(50);
// Shorter waits are spun: ppoll() takes longer than this to come back on a loaded machine.
constexpr auto kSpinBelow = std::chrono::microseconds(50);

// The manifest's rig when it has a readable one (the addresses the bundle was recorded with), else
// rig_path: the same rule BundleReader applies, decided here so that --rig can name the daemon's
// rig without re-matching the recording against it.
bundle::BundleOpenOptions open_options_for(const std::string& dir, const std::string& rig_path) {
  bundle::BundleOpenOptions o;
  if (rig_path.empty()) return o;
  try {
    const bundle::Manifest m = bundle::read_manifest((fs::path(dir) / bundle::kManifest).string());
    (void)config::parse_rig_config(m.rig_yaml, "manifest.json rig_yaml");
  } catch (const std::exception&) {
    o.rig_path = rig_path;
  }
  return o;
}

// The last host time of the bundle, for progress: the manifest's, else can.log's last line.
HostNs bundle_end_host_ns(const bundle::BundleReader& reader) {
  if (reader.manifest() && reader.manifest()->end_host_ns > 0) return reader.manifest()->end_host_ns;
  HostNs end = 0;
  io::CandumpReader can((fs::path(reader.dir()) / bundle::kCanLog).string());
  io::CanLogRecord r;
  while (can.next(r)) end = r.host_ns;
  return end;
}

HostNs realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<HostNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The foreign device's socket (lidar_foreign): its own address, any port.
int open_foreign_sender(const std::string& from) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "socket for the foreign sender " + from);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ::inet_pton(AF_INET, from.c_str(), &a.sin_addr);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::system_error(e, std::generic_category(), "bind the foreign sender to " + from + " (lidar_foreign from=)");
  }
  return fd;
}

std::string rig_can_end(const config::RigConfig& rig) {
  return rig.time_server.transport == config::CanTransportKind::kUnix
             ? "UNIX socket " + rig.time_server.unix_address
             : "CAN interface " + rig.time_server.can_interface;
}

}  // namespace

struct ReplaySession::Devices {
  Devices(const LidarRoutes& routes, const ReplaySessionOptions& o, std::vector<CaptureEvent> captures)
      : lidar(routes),
        can(open_time_server_end(o.target_rig)),
        emulator(emulator_options(o.target_rig)),
        stager(o.bundle_dir, std::move(captures),
               o.target_rig.camera.backend == config::CameraBackendKind::kDirectory ? o.target_rig.camera.directory
                                                                                    : std::string()) {}

  static xsens::emulator::Mti3EmulatorOptions emulator_options(const config::RigConfig& rig) {
    xsens::emulator::Mti3EmulatorOptions e;
    e.link_path = rig.imu.device;
    // A daemon busy for a moment must not lose IMU bytes the check then blames on its recorder.
    e.full_wait = std::chrono::milliseconds(1000);
    return e;
  }

  LidarSender lidar;
  std::unique_ptr<timeserver::CanTransport> can;
  Mti3Emulator emulator;
  CaptureStager stager;
  CaptureIdUnwrapper capture_ids;
  std::unique_ptr<detail::TimeServerQueue> time_server;
};

ReplaySession::ReplaySession(ReplaySessionOptions options)
    : options_(std::move(options)), created_(Clock::now()) {
  if (!fs::is_directory(options_.bundle_dir)) {
    throw std::runtime_error(options_.bundle_dir + ": no such bundle folder");
  }
  open_options_ = open_options_for(options_.bundle_dir, options_.rig_path);
  reader_ = std::make_unique<bundle::BundleReader>(options_.bundle_dir, open_options_);
  routes_ = std::make_unique<LidarRoutes>(reader_->rig(), options_.target_rig);
  imu_ = load_imu_stream((fs::path(options_.bundle_dir) / bundle::kImuXbus).string());
  end_host_ns_ = bundle_end_host_ns(*reader_);
  devices_ = std::make_unique<Devices>(*routes_, options_, reader_->captures());
  devices_->emulator.set_stream(imu_.bytes);
  devices_->time_server = std::make_unique<detail::TimeServerQueue>(
      *devices_->can, devices_->emulator, options_.can_give_up, rig_can_end(options_.target_rig),
      [this](const detail::TimeServerAction& a, Clock::time_point at) { on_time_server_sent(a, at); });

  summary_.bundle = options_.bundle_dir;
  summary_.speed = options_.speed;
  summary_.lidar_routes = routes_->sockets();
  summary_.warnings = reader_->warnings();
  for (const std::string& id : routes_->lidars_not_in_target()) {
    summary_.warnings.push_back("lidar " + id + " of the bundle is not in the daemon's rig: its datagrams are not sent");
  }
  if (devices_->emulator.stream_messages_left() != imu_.messages()) {
    summary_.warnings.push_back("the emulator frames imu.xbus into " +
                                std::to_string(devices_->emulator.stream_messages_left()) + " messages, the reader into " +
                                std::to_string(imu_.messages()) + ": pulses and messages may not pair");
  }
  if (!devices_->stager.can_stage()) {
    summary_.warnings.emplace_back("the daemon's camera backend is not `directory`: no images are staged for captures");
  }
  summary_.imu.bytes_not_played = imu_.bytes_after_last_message;
  sent_.lidar_datagrams.assign(routes_->sockets().size(), 0);
  if (!options_.faults.empty()) {
    faults_ = std::make_unique<FaultPlan>(options_.faults, *routes_, options_.fault_seed);
    if (const auto from = faults_->foreign_source()) foreign_fd_ = open_foreign_sender(*from);
  }
  if (!options_.sent_log_dir.empty()) {
    sent_files_ = std::make_unique<SentLogFiles>(options_.sent_log_dir);
    sent_.files_dir = options_.sent_log_dir;
  }
}

ReplaySession::~ReplaySession() {
  if (foreign_fd_ >= 0) ::close(foreign_fd_);
}

std::vector<FaultTimeline> ReplaySession::fault_timeline() const {
  return faults_ ? faults_->timeline() : std::vector<FaultTimeline>{};
}

bool ReplaySession::send_lidar(std::size_t route, std::span<const std::uint8_t> payload, bool foreign) {
  const LidarSocketRoute& s = routes_->sockets()[route];
  int err = 0;
  io::UdpEndpoint src = s.src;
  if (foreign) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(s.dst.port);
    std::memcpy(&to.sin_addr.s_addr, s.dst.ip.data(), 4);
    sockaddr_in me{};
    socklen_t len = sizeof me;
    ::getsockname(foreign_fd_, reinterpret_cast<sockaddr*>(&me), &len);
    std::memcpy(src.ip.data(), &me.sin_addr.s_addr, 4);
    src.port = ntohs(me.sin_port);
    if (::sendto(foreign_fd_, payload.data(), payload.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) < 0) {
      err = errno;
    }
  } else {
    err = devices_->lidar.send(route, payload);
  }
  if (err != 0) {
    abort("sending " + (foreign ? std::string("foreign datagram to ") : s.label + " ") + io::format_endpoint(src) +
          " -> " + io::format_endpoint(s.dst) + " failed: " + std::strerror(err));
    return false;
  }
  if (sent_files_) sent_files_->lidar(src, s.dst, payload);
  if (foreign) {
    ++sent_.foreign_datagrams;
  } else {
    ++sent_.lidar_datagrams[route];
  }
  return true;
}

void ReplaySession::stamp_fault_edges() {
  const HostNs now = realtime_ns();
  const std::vector<FaultTimeline>& t = faults_->timeline();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i].began && t[i].began_host_ns == 0) faults_->stamp_began(i, now);
    if (t[i].ended && t[i].ended_host_ns == 0) faults_->stamp_ended(i, now);
  }
}

void ReplaySession::do_device_action(const DueAction& a) {
  Mti3Emulator& emu = devices_->emulator;
  if (a.action != DeviceAction::kCanGone && a.action != DeviceAction::kCanBack) sent_.imu_faulted = true;
  switch (a.action) {
    case DeviceAction::kImuGarbage:
      emu.inject(a.bytes);
      break;
    case DeviceAction::kImuBadChecksum:
      emu.corrupt_next_checksums(a.count);
      break;
    case DeviceAction::kImuUnplug:
      sent_.imu_line_cuts.push_back(Clock::now());
      emu.unplug();
      break;
    case DeviceAction::kImuReplug:
      emu.replug();
      break;
    case DeviceAction::kImuMute:
      sent_.imu_line_cuts.push_back(Clock::now());
      emu.set_muted(true);
      break;
    case DeviceAction::kImuUnmute:
      emu.set_muted(false);
      break;
    case DeviceAction::kImuReboot:
      sent_.imu_line_cuts.push_back(Clock::now());
      emu.reboot();
      break;
    case DeviceAction::kCanGone:
      can_gone_ = true;
      break;
    case DeviceAction::kCanBack:
      can_gone_ = false;
      break;
  }
}

bool ReplaySession::run_faults(double t_s) {
  if (!faults_) return true;
  for (const DueAction& a : faults_->actions_due(t_s)) do_device_action(a);
  outgoing_.clear();
  faults_->foreign_due(t_s, outgoing_);
  for (const OutgoingDatagram& d : outgoing_) {
    if (!send_lidar(d.route, d.payload, true)) return false;
  }
  stamp_fault_edges();
  return true;
}

const config::RigConfig& ReplaySession::bundle_rig() const { return reader_->rig(); }

bool ReplaySession::still_going() {
  const auto now = Clock::now();
  if (now - last_keep_going_check_ < kKeepGoingPeriod) return !summary_.aborted;
  last_keep_going_check_ = now;
  if (options_.keep_going && !options_.keep_going()) abort("the daemon is gone");
  return !summary_.aborted;
}

void ReplaySession::abort(const std::string& reason) {
  if (summary_.aborted) return;
  summary_.aborted = true;
  summary_.abort_reason = reason;
}

bool ReplaySession::flush_time_server() {
  if (devices_->time_server->flush() == detail::TimeServerQueue::Flush::kFailed) {
    abort(devices_->time_server->error());
    return false;
  }
  return true;
}

bool ReplaySession::wait_until(Clock::time_point until) {
  const int fd = devices_->can->poll_fd();
  for (;;) {
    if (!still_going() || !flush_time_server()) return false;
    auto now = Clock::now();
    if (now >= until) return true;
    const bool retrying = !devices_->time_server->empty();
    if (!retrying && until - now < kSpinBelow) {
      while (Clock::now() < until) {
      }
      return true;
    }
    // Wake at least every keep-going period, so a long gap in the bundle still notices a dead
    // daemon, and every retry period while a CAN frame waits for room.
    const auto wait = std::min<Clock::duration>({until - now, kKeepGoingPeriod,
                                                 retrying ? Clock::duration(kCanRetryPause) : Clock::duration::max()});
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count();
    const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
    pollfd p{fd, POLLIN, 0};
    if (::ppoll(&p, 1, &ts, nullptr) > 0 && (p.revents & POLLIN) != 0) serve_triggers();
  }
}

bool ReplaySession::wait_for_imu_configuration() {
  imu_waited_ = true;
  Mti3Emulator& emu = devices_->emulator;
  const auto deadline = Clock::now() + options_.imu_configure_timeout;
  for (;;) {
    // Configured = this emulator has acknowledged a GoToMeasurement: a state of measurement alone
    // can also be its power-up fallback (nobody answered WakeUp), which no daemon asked for.
    if (emu.requests(xsens::mid::kGoToMeasurement) > 0 && emu.state() == EmulatorState::kMeasurement) {
      summary_.imu.configured = true;
      summary_.imu.configured_after_s = std::chrono::duration<double>(Clock::now() - created_).count();
      go_to_measurement_at_start_ = emu.requests(xsens::mid::kGoToMeasurement);
      return true;
    }
    const auto next = Clock::now() + std::chrono::milliseconds(5);
    if (next > deadline || !wait_until(next)) return false;
  }
}

void ReplaySession::serve_triggers() {
  std::array<timeserver::ReceivedCanFrame, 16> frames{};
  const timeserver::TsIds& ids = options_.target_rig.time_server.ids;
  for (;;) {
    const std::size_t n = devices_->can->receive(frames);
    for (std::size_t i = 0; i < n; ++i) {
      const timeserver::TsDecodeResult r = timeserver::decode_ts_frame(frames[i].frame, ids);
      const auto* trigger = r.ok() ? std::get_if<timeserver::CamTriggerCommand>(&r.message) : nullptr;
      if (trigger == nullptr) {
        ++summary_.can.frames_received_other;
        continue;
      }
      if (can_gone_) {
        ++summary_.triggers_unanswered_by_faults;  // the bus is gone: the trigger reaches nobody
        continue;
      }
      answer_trigger(trigger->capture_id, trigger->lens_mask);
    }
    if (n < frames.size()) return;
  }
}

void ReplaySession::answer_trigger(std::uint8_t low_id, std::uint8_t lens_mask) {
  CameraReplayStats& cam = summary_.camera;
  ++cam.triggers;
  const std::uint32_t id = devices_->capture_ids.full_id(low_id);
  cam.capture_ids.push_back(id);
  CameraFaultDecision fault;
  if (faults_) {
    fault = faults_->on_trigger(recorded_s(last_sent_host_ns_));
    stamp_fault_edges();
  }
  std::vector<int> withheld;
  if (fault.missing_lens) withheld.push_back(*fault.missing_lens);
  if (fault.no_images || fault.no_answer) withheld = {0, 1, 2, 3};
  // The images first: the daemon fetches them as soon as it reads the answer.
  try {
    const StagedCapture staged = devices_->stager.stage(id, withheld);
    cam.images_staged += staged.images;
    if (staged.images == 0) ++cam.triggers_without_images;
    for (const std::string& f : staged.missing) {
      summary_.warnings.push_back("capture " + std::to_string(id) + ": " + f +
                                  " is listed in captures.jsonl but not in the bundle: not staged");
    }
  } catch (const std::exception& e) {
    ++cam.triggers_without_images;
    summary_.warnings.push_back("capture " + std::to_string(id) + ": staging its images failed: " + e.what());
  }
  if (fault.no_answer) {
    ++summary_.triggers_unanswered_by_faults;
    return;
  }
  timeserver::CamFiredEvent fired;
  fired.capture_id = low_id;
  fired.lens_mask = lens_mask;
  if (!have_pps_) {
    ++cam.triggers_before_pps;
  } else if (options_.speed.max) {
    // No wall-to-recording mapping at max speed: the recording's time is that of the last record sent.
    fired.us_since_pps = us_since_pps(std::chrono::nanoseconds(last_sent_host_ns_ - pps_host_ns_), 1.0);
  } else {
    fired.us_since_pps = us_since_pps(Clock::now() - pps_due_, options_.speed.factor);
  }
  detail::TimeServerAction a;
  a.frame = timeserver::encode_ts_frame(fired, options_.target_rig.time_server.ids);
  a.due = Clock::now();
  a.answer = true;
  devices_->time_server->push(a);
  flush_time_server();
}

void ReplaySession::on_time_server_sent(const detail::TimeServerAction& a, Clock::time_point at) {
  const auto late = std::chrono::duration_cast<std::chrono::nanoseconds>(at - a.due);
  if (a.kind == detail::TimeServerAction::Kind::kPulse) {
    sent_.imu_pulses.push_back(a.pulse);
    if (!options_.speed.max) {
      summary_.lateness.imu.add(late);
      summary_.lateness.all.add(late);
    }
    return;
  }
  sent_.can_frames.push_back(a.frame);
  sent_.can_sent_ns.push_back(realtime_ns());
  if (a.answer) {
    ++summary_.camera.answered;  // its lateness is the daemon's wait, not the schedule's
    return;
  }
  ++summary_.can.frames_sent;
  const std::uint16_t pps = options_.target_rig.time_server.ids.pps;
  if ((a.frame.can_id & CAN_SFF_MASK) == pps && (a.frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) == 0) {
    have_pps_ = true;
    pps_due_ = a.due;  // the instant it stands for on the replay clock, whatever the send jitter
    pps_host_ns_ = a.host_ns;
  }
  if (!options_.speed.max) {
    summary_.lateness.can.add(late);
    summary_.lateness.all.add(late);
  }
}

void ReplaySession::report_progress(bool force) {
  if (!options_.progress) return;
  const auto now = Clock::now();
  if (!force && now - last_progress_ < kProgressPeriod) return;
  last_progress_ = now;
  ReplayProgress p;
  const double span = static_cast<double>(end_host_ns_ - origin_host_ns_);
  p.fraction = span > 0 ? std::clamp(static_cast<double>(last_sent_host_ns_ - origin_host_ns_) / span, 0.0, 1.0) : 0.0;
  if (force) p.fraction = 1.0;
  for (const std::uint64_t n : sent_.lidar_datagrams) p.lidar_datagrams += n;
  p.imu_messages = sent_.imu_pulses.size();
  p.can_frames = summary_.can.frames_sent;
  p.triggers_answered = summary_.camera.answered;
  p.late_p99 = summary_.lateness.all.quantile(0.99);
  options_.progress(p);
}

ReplaySummary ReplaySession::play() {
  if (!imu_waited_) wait_for_imu_configuration();
  // Wake-ups as asked, not up to the default 50 µs later: the schedule's jitter is the point.
  ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const timeserver::TsIds& bundle_ids = reader_->rig().time_server.ids;

  // Messages the reader could not place before the first pulse carry host time 0; the schedule
  // starts at the first record with a real stamp and plays those at once.
  std::vector<bundle::BundleRecord> before_origin;
  bundle::BundleRecord rec;
  bool have = reader_->next(rec);
  while (have && rec.host_ns <= 0) {
    before_origin.push_back(rec);
    have = reader_->next(rec);
  }
  origin_host_ns_ = have ? rec.host_ns : 0;
  last_sent_host_ns_ = origin_host_ns_;
  const ReplaySchedule schedule(Clock::now(), origin_host_ns_, options_.speed);
  Pacer pacer([] { return Clock::now(); }, [this](Clock::time_point t) { return wait_until(t); });
  std::size_t since_serve = 0;

  auto play_one = [&](const bundle::BundleRecord& r) {
    int route = -1;
    detail::TimeServerAction action;
    std::optional<timeserver::CamTriggerCommand> recorded_trigger;  // due for the operator
    switch (r.kind) {
      case bundle::StreamKind::kLidar:
        route = routes_->route(r.lidar.lidar_index, r.lidar.is_difop);
        if (route < 0) {
          ++summary_.lidar_unrouted;
          return;
        }
        break;
      case bundle::StreamKind::kCan: {
        timeserver::LoggedCanFrame can{};
        if (!timeserver::from_can_log_record(r.can, bundle_ids, can, nullptr)) {
          ++summary_.can.unusable_records;
          return;
        }
        // Only the camera's frames are decoded; the others go out as they were.
        const std::optional<timeserver::TsFrameKind> kind =
            timeserver::frame_kind_of(can.frame.can_id & CAN_SFF_MASK, bundle_ids);
        if (can.direction == timeserver::CanDirection::kHostToTs) {
          ++summary_.can.host_frames_skipped;  // the daemon under test sends its own triggers
          if (operator_ == nullptr || kind != timeserver::TsFrameKind::kCamTrigger) return;
          const timeserver::TsDecodeResult decoded = timeserver::decode_ts_frame(can.frame, bundle_ids);
          if (!decoded.ok()) return;
          recorded_trigger = std::get<timeserver::CamTriggerCommand>(decoded.message);
          break;  // paced like any record, then handed to the operator
        }
        if (kind == timeserver::TsFrameKind::kCamFired && timeserver::decode_ts_frame(can.frame, bundle_ids).ok()) {
          ++summary_.can.recorded_fired_skipped;
          return;
        }
        action.frame = can.frame;
        break;
      }
      case bundle::StreamKind::kImu:
        if (!summary_.imu.configured) return;
        action.kind = detail::TimeServerAction::Kind::kPulse;
        action.pulse = {r.imu.pulse_seq, r.imu.paired};
        break;
    }
    const Clock::time_point due = schedule.due(r.host_ns);
    std::chrono::nanoseconds late{0};
    if (!still_going()) return;  // also when behind schedule, where no wait would look
    if (options_.speed.max) {
      if (++since_serve % 64 == 0 && !wait_until(Clock::now())) return;  // answer triggers between bursts
    } else {
      const auto l = pacer.await(due);
      if (!l) return;
      late = std::chrono::duration_cast<std::chrono::nanoseconds>(*l);
    }
    last_sent_host_ns_ = std::max(last_sent_host_ns_, r.host_ns);
    report_progress(false);
    const double t_s = recorded_s(r.host_ns);
    if (!run_faults(t_s)) return;
    if (recorded_trigger) {
      ++summary_.can.captures_due;
      operator_->capture_due({r.host_ns, recorded_trigger->capture_id, recorded_trigger->lens_mask});
      return;
    }
    if (r.kind == bundle::StreamKind::kCan && faults_ != nullptr) {
      const std::optional<timeserver::TsFrameKind> kind =
          timeserver::frame_kind_of(action.frame.can_id & CAN_SFF_MASK, bundle_ids);
      if (kind && faults_->drop_time_server_frame(t_s, *kind)) {
        ++summary_.can_frames_dropped_by_faults;
        stamp_fault_edges();
        return;
      }
    }
    if (r.kind != bundle::StreamKind::kLidar) {
      action.due = due;
      action.host_ns = r.host_ns;
      devices_->time_server->push(action);
      flush_time_server();  // lateness is counted when it goes out
      return;
    }
    const auto lidar_route = static_cast<std::size_t>(route);
    if (faults_ == nullptr) {
      // Without faults the bundle's bytes go out as they are (no copy on the hot path).
      if (!send_lidar(lidar_route, r.lidar.udp.payload, false)) return;
    } else {
      outgoing_.clear();
      faults_->on_lidar_datagram(t_s, lidar_route, r.lidar.udp.payload, outgoing_);
      if (outgoing_.empty()) ++summary_.lidar_datagrams_dropped_by_faults;
      for (const OutgoingDatagram& d : outgoing_) {
        if (!send_lidar(d.route, d.payload, false)) return;
      }
      stamp_fault_edges();
    }
    if (!options_.speed.max) {
      summary_.lateness.lidar.add(late);
      summary_.lateness.all.add(late);
    }
  };

  for (const bundle::BundleRecord& r : before_origin) {
    if (summary_.aborted) break;
    play_one(r);
  }
  while (have && !summary_.aborted) {
    play_one(rec);
    have = reader_->next(rec);
  }
  // Faults still holding end with the bundle (the IMU plugged back in, the bus back), so the
  // daemon is stopped on a whole rig.
  if (faults_) {
    for (const DueAction& a : faults_->finish(recorded_s(last_sent_host_ns_))) do_device_action(a);
    stamp_fault_edges();
  }
  // What the time server still holds goes out as the daemon takes it (or the give-up aborts).
  while (!devices_->time_server->empty() && wait_until(Clock::now() + kCanRetryPause)) {
  }
  summary_.wall_s = std::chrono::duration<double>(Clock::now() - schedule.start()).count();
  summary_.recorded_s = static_cast<double>(last_sent_host_ns_ - origin_host_ns_) * 1e-9;
  if (!summary_.aborted) summary_.dropped_tails = reader_->dropped_tails();
  summary_.lidar_sockets = devices_->lidar.stats();
  summary_.can.send_retries = devices_->time_server->retries();
  finish_imu_stats();
  report_progress(true);
  return summary_;
}

void ReplaySession::finish_imu_stats() {
  Mti3Emulator& emu = devices_->emulator;
  const std::uint64_t pulses = sent_.imu_pulses.size();
  // pulse() hands over to the emulator's thread: give it a moment to write the last messages.
  emu.wait_for([pulses](const Mti3Emulator& e) { return e.messages_sent() >= pulses; }, std::chrono::seconds(3));
  ImuReplayStats& s = summary_.imu;
  sent_.imu_messages_written = emu.messages_sent();
  sent_.imu_reconfigured = summary_.imu.configured && emu.requests(xsens::mid::kGoToMeasurement) != go_to_measurement_at_start_;
  s.reconfigured = sent_.imu_reconfigured;
  s.messages_sent = sent_.imu_messages_written;
  sent_.imu_writes = emu.measurement_log();
  s.messages_not_sent = imu_.messages() - std::min<std::uint64_t>(imu_.messages(), s.messages_sent);
  s.bytes_sent = emu.measurement_bytes().size();
  const std::uint64_t expected = s.messages_sent == 0 ? 0 : imu_.chunk_end[s.messages_sent - 1];
  if (!s.reconfigured && s.bytes_sent != expected) {
    summary_.warnings.push_back("the emulator wrote " + std::to_string(s.bytes_sent) + " of the " +
                                std::to_string(expected) +
                                " IMU bytes of its messages: the daemon did not read the pty for over a second");
  }
  if (s.reconfigured) {
    summary_.warnings.emplace_back(
        "the daemon configured the IMU again during the replay: messages answer later pulses than recorded");
  }
}

void ReplaySession::write_sent_log() {
  if (!sent_files_) return;
  sent_.imu_writes = devices_->emulator.measurement_log();
  sent_files_->finish(sent_.can_frames, sent_.can_sent_ns, sent_.imu_writes);
}

void ReplaySession::serve(std::chrono::milliseconds duration) { wait_until(Clock::now() + duration); }

bool ReplaySession::serve_while_operator_busy(std::chrono::milliseconds limit) {
  const auto deadline = Clock::now() + limit;
  while (operator_ != nullptr && operator_->busy()) {
    if (Clock::now() >= deadline || !wait_until(Clock::now() + std::chrono::milliseconds(5))) return false;
  }
  return true;
}

}  // namespace armap::replay
