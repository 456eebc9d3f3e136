#include "armap/daemon/recorder_stage.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_recovery.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/camera/lens_image.hpp"
#include "armap/daemon/host_clock.hpp"
#include "armap/io/durable_file.hpp"
#include "armap/io/xbus_message.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/xsens/message_ids.hpp"

namespace armap::daemon {
namespace {

namespace fs = std::filesystem;

// A text file's records: its lines that are not comments (the pose log: one TUM pose a line).
std::uint64_t count_records(const fs::path& path) {
  std::ifstream in(path);
  std::uint64_t records = 0;
  for (std::string line; std::getline(in, line);) records += !line.empty() && line[0] != '#' ? 1 : 0;
  return records;
}

std::string session_folder_name(HostNs now) {
  const std::time_t t = static_cast<std::time_t>(now / 1'000'000'000);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char name[32];
  std::strftime(name, sizeof name, "%Y%m%dT%H%M%SZ", &tm);
  return name;
}

std::optional<std::uint64_t> free_bytes(const std::string& dir) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) return std::nullopt;
  return static_cast<std::uint64_t>(s.f_bavail) * s.f_frsize;
}

}  // namespace

std::vector<std::string> recover_interrupted_bundles(const std::string& root) {
  std::vector<std::string> lines;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return lines;
  for (const fs::directory_entry& e : fs::directory_iterator(root, ec)) {
    const fs::path manifest = e.path() / bundle::kManifest;
    if (!e.is_directory() || !fs::exists(manifest)) continue;
    try {
      if (bundle::read_manifest(manifest.string()).closing_state != bundle::ClosingState::kRecording) continue;
      const bundle::RecoveryResult r = bundle::recover_bundle(e.path().string());
      std::string line = e.path().string() + ": recovered after an interrupted session";
      for (const bundle::StreamTail& t : r.tails) {
        line += "; " + t.file + " " + std::to_string(t.records) + " records";
        if (!t.tail.empty()) line += " (" + t.describe() + ")";
      }
      lines.push_back(line);
    } catch (const std::exception& ex) {
      lines.push_back(e.path().string() + ": could not be recovered: " + ex.what());
    }
  }
  return lines;
}

RecorderStage::RecorderStage(const config::RigConfig& rig, RecorderOptions options, DaemonRings& rings,
                             DaemonHealth& health, SessionControl& control, std::atomic<bool>& recording)
    : rig_(rig),
      options_(std::move(options)),
      rings_(rings),
      health_(health),
      control_(control),
      recording_(recording) {
  frame_.reserve(LidarDatagramItem::kCapacity + 64);
}

RecorderStage::~RecorderStage() {
  if (writer_) {
    try {
      writer_->close();
    } catch (const std::exception&) {
      // The manifest stays `recording`; the next start recovers the bundle.
    }
  }
}

void RecorderStage::fail(const std::string& why) {
  bump(health_.recorder.write_errors);
  rings_.recorder_notices.post(NoticeLevel::kError, "recorder: %s", why.c_str());
  health_.recorder.set_bundle(writer_ ? writer_->dir() : std::string(), why);
  recording_.store(false);
  writer_.reset();  // its manifest says `recording`: the next start recovers the bundle
  health_.recorder.state.store(static_cast<int>(RecorderState::kError));
}

std::string RecorderStage::why_not_a_session_folder(const std::string& dir) const {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return {};
  if (!fs::is_directory(dir, ec)) return "is a file, not a folder";
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    // The daemon's own files of this session (the pose log opens before the session starts).
    if (std::find(extra_files_.begin(), extra_files_.end(), name) == extra_files_.end()) return "holds " + name;
  }
  return {};
}

SessionAnswer RecorderStage::start(const SessionRequest& r) {
  SessionAnswer a;
  a.request_id = r.request_id;
  a.kind = SessionRequest::Kind::kStart;
  if (writer_) {
    a.reason = "a session is already recording into " + writer_->dir();
    a.bundle_dir = writer_->dir();
    return a;
  }
  const HostNs now = realtime_ns();
  const std::string dir = !r.dir.empty() ? r.dir : (fs::path(rig_.daemon.bundle_root) /
                                                    (r.name.empty() ? session_folder_name(now) : r.name))
                                                       .string();
  const auto free = free_bytes(fs::path(dir).parent_path().string());
  const std::uint64_t limit = static_cast<std::uint64_t>(rig_.daemon.min_free_disk_mb) << 20;
  if (free && *free < limit) {
    a.reason = "refused: " + std::to_string(*free >> 20) + " MB free below " + fs::path(dir).parent_path().string() +
               ", under the rig's limit (daemon.min_free_disk_mb = " + std::to_string(rig_.daemon.min_free_disk_mb) +
               ")";
    health_.recorder.disk_low.store(1);
    return a;
  }
  try {
    std::error_code ec;
    if (const std::string other = why_not_a_session_folder(dir); !other.empty()) {
      // Never mix a session's files with someone else's (or an older bundle's).
      a.reason = "cannot start a bundle: " + dir + " " + other + " (a session's folder must be new or empty)";
      return a;
    }
    if (fs::is_directory(dir, ec) && fs::is_empty(dir, ec)) fs::remove(dir, ec);  // --record into an empty folder
    bundle::BundleWriterOptions o;
    o.software_version = options_.software_version;
    o.rig_yaml = options_.rig_yaml;
    o.rig_source = options_.rig_source;
    writer_ = std::make_unique<bundle::BundleWriter>(dir, o);
  } catch (const std::exception& e) {
    a.reason = std::string("cannot start a bundle: ") + e.what();
    return a;
  }
  first_pulse_host_ns_.reset();
  imu_started_ = false;
  imu_framer_ = std::make_unique<io::XbusFramer>();
  records_ = 0;
  last_sync_ns_ = now;
  health_.recorder.bytes.store(0);
  health_.recorder.started_host_ns.store(static_cast<std::uint64_t>(now));
  health_.recorder.disk_low.store(0);
  health_.recorder.set_bundle(dir, "");
  health_.recorder.state.store(static_cast<int>(RecorderState::kRecording));
  recording_.store(true);
  rings_.recorder_notices.post(NoticeLevel::kInfo, "recording into %s", dir.c_str());
  a.ok = true;
  a.bundle_dir = dir;
  return a;
}

SessionAnswer RecorderStage::start_before_run(const std::string& dir) {
  return start({SessionRequest::Kind::kStart, 0, "", dir});
}

void RecorderStage::stop_session(std::uint64_t request_id, const std::string& why) {
  SessionAnswer a;
  a.request_id = request_id;
  a.kind = SessionRequest::Kind::kStop;
  if (!writer_) {
    a.reason = "no session is recording";
    control_.answer(a);
    return;
  }
  health_.recorder.state.store(static_cast<int>(RecorderState::kStopping));
  recording_.store(false);
  // A producer that read `recording` just before it turned false may still push one item:
  // give them a moment, then take everything that is in the rings.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  while (drain(1 << 20) > 0) {
  }
  // The CAN frames held for ordering go first: the first pulse among them lets the IMU bytes that
  // wait for it into imu.xbus, which the second drain writes.
  can_order_.flush([this](const CanFrameItem& item) { write_can(item); });
  while (drain(1 << 20) > 0) {
  }
  can_order_.flush([this](const CanFrameItem& item) { write_can(item); });
  lidar_order_.flush([this](const LidarDatagramItem& item) { write_lidar(item); });
  const std::string dir = writer_->dir();
  try {
    for (const std::string& f : extra_files_) {
      if (fs::exists(fs::path(dir) / f)) writer_->register_file(f, count_records(fs::path(dir) / f));
    }
    writer_->close();
    const double seconds = static_cast<double>(realtime_ns() - static_cast<HostNs>(read(health_.recorder.started_host_ns))) * 1e-9;
    char text[200];
    std::snprintf(text, sizeof text, "closed clean (%s): %.1f s, %.1f MB", why.c_str(), seconds,
                  static_cast<double>(read(health_.recorder.bytes)) / 1e6);
    a.ok = true;
    a.reason = text;
    rings_.recorder_notices.post(NoticeLevel::kInfo, "%s: %s", dir.c_str(), text);
  } catch (const std::exception& e) {
    a.reason = std::string("close failed: ") + e.what();
    rings_.recorder_notices.post(NoticeLevel::kError, "%s: %s", dir.c_str(), a.reason.c_str());
  }
  a.bundle_dir = dir;
  writer_.reset();
  health_.recorder.state.store(static_cast<int>(RecorderState::kIdle));
  control_.answer(a);
}

void RecorderStage::handle_requests() {
  while (auto r = control_.take_request()) {
    if (r->kind == SessionRequest::Kind::kStart) {
      control_.answer(start(*r));
    } else {
      stop_session(r->request_id, "stop requested");
    }
  }
}

void RecorderStage::write_lidar(const LidarDatagramItem& item) {
  io::build_udp_frame_into(frame_, item.src, item.dst, {item.bytes.data(), item.size}, ip_id_++);
  writer_->write_lidar_frame(item.host_ns, frame_);
  bump(health_.recorder.bytes, frame_.size() + 16);  // + the pcap record header
}

void RecorderStage::write_can(const CanFrameItem& item) {
  if (!first_pulse_host_ns_ && !item.sent_by_host && item.frame.can_id == rig_.time_server.ids.imu_pulse) {
    first_pulse_host_ns_ = item.host_ns;
  }
  writer_->write_can(timeserver::to_can_log_record(item.frame, item.host_ns, rig_.time_server.can_interface));
  bump(health_.recorder.bytes, 40);  // one can.log line
}

bool RecorderStage::write_imu(const ImuBytesItem& item) {
  std::span<const std::uint8_t> bytes(item.bytes.data(), item.size);
  if (!imu_started_) {
    if (!first_pulse_host_ns_) return false;  // wait: the first pulse frame may still be on its way
    if (item.host_ns < *first_pulse_host_ns_) return true;  // answers a pulse before the bundle's first
    // The first message read after the first pulse answers it: start at its preamble.
    std::size_t i = 0;
    while (i + 2 < bytes.size() &&
           !(bytes[i] == io::kXbusPreamble && bytes[i + 1] == io::kXbusMasterBusId && bytes[i + 2] == xsens::mid::kMtData2)) {
      ++i;
    }
    if (i + 2 >= bytes.size()) return true;  // no message starts in this read
    bytes = bytes.subspan(i);
    imu_started_ = true;
  }
  // The manifest counts whole messages, as a reader of imu.xbus will find them.
  imu_framer_->push(bytes);
  std::uint64_t messages = 0;
  while (imu_framer_->next(imu_message_)) ++messages;
  writer_->write_imu_bytes(bytes, messages);
  bump(health_.recorder.bytes, bytes.size());
  return true;
}

void RecorderStage::write_capture(CaptureOutcome& outcome) {
  CaptureEvent event = outcome.result.event;
  event.files.clear();
  for (std::size_t k = 0; k < outcome.result.lenses.size(); ++k) {
    const camera::LensResult& lens = outcome.result.lenses[k];
    if (!lens.ok) continue;
    const std::string rel = camera::lens_image_path(event.capture_id, static_cast<int>(k), lens.image.format);
    const fs::path path = fs::path(writer_->dir()) / rel;
    fs::create_directories(path.parent_path());
    io::write_file_durably(path.string(), std::string_view(reinterpret_cast<const char*>(lens.image.bytes.data()),
                                                           lens.image.bytes.size()));
    event.files.push_back(rel);
    bump(health_.recorder.bytes, lens.image.bytes.size());
  }
  writer_->write_capture(event);
}

std::size_t RecorderStage::drain(std::size_t max_items) {
  if (!writer_) {
    // No session: what is in the rings was received before the last stop or after it: dropped.
    while (rings_.lidar_to_recorder.front()) rings_.lidar_to_recorder.pop();
    while (rings_.imu_to_recorder.front()) rings_.imu_to_recorder.pop();
    while (rings_.can_to_recorder.front()) rings_.can_to_recorder.pop();
    while (rings_.captures_to_recorder.front()) rings_.captures_to_recorder.pop();
    return 0;
  }
  std::size_t n = 0;
  // CAN first: the first pulse decides where imu.xbus starts.
  for (; n < max_items; ++n) {
    CanFrameItem* c = rings_.can_to_recorder.front();
    if (!c) break;
    can_order_.add(*c, [this](const CanFrameItem& item) { write_can(item); });
    rings_.can_to_recorder.pop();
  }
  for (; n < max_items; ++n) {
    ImuBytesItem* b = rings_.imu_to_recorder.front();
    if (!b || !write_imu(*b)) break;
    rings_.imu_to_recorder.pop();
  }
  for (; n < max_items; ++n) {
    LidarDatagramItem* d = rings_.lidar_to_recorder.front();
    if (!d) break;
    lidar_order_.add(*d, [this](const LidarDatagramItem& item) { write_lidar(item); });
    rings_.lidar_to_recorder.pop();
  }
  while (CaptureOutcomePtr* c = rings_.captures_to_recorder.front()) {
    write_capture(**c);
    rings_.captures_to_recorder.pop();
    ++n;
  }
  records_ += n;
  return n;
}

void RecorderStage::check_disk(HostNs now) {
  if (now - last_disk_check_ns_ < 1'000'000'000) return;
  last_disk_check_ns_ = now;
  const std::string dir = writer_ ? writer_->dir() : rig_.daemon.bundle_root;
  if (const auto free = free_bytes(dir)) {
    health_.recorder.free_bytes.store(*free);
    const std::uint64_t limit = static_cast<std::uint64_t>(rig_.daemon.min_free_disk_mb) << 20;
    if (writer_ && *free < limit) {
      health_.recorder.disk_low.store(1);
      rings_.recorder_notices.post(NoticeLevel::kError,
                                   "recorder: %llu MB free, under the rig's limit of %lld MB: closing the bundle",
                                   static_cast<unsigned long long>(*free >> 20),
                                   static_cast<long long>(rig_.daemon.min_free_disk_mb));
      stop_session(0, "disk almost full");
    }
  }
}

void RecorderStage::run(const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    bump(health_.recorder.heartbeat);
    if (control_.pending()) handle_requests();
    const HostNs now = realtime_ns();
    const std::uint64_t backlog = recorder_backlog_permille(rings_);
    health_.recorder.backlog_permille.store(backlog);
    // Half full: at this rate the rings overflow within backlog_s / 2 seconds. Said when it starts
    // and when it ends (the pad shows DISK_TOO_SLOW meanwhile).
    const bool slow = writer_ && backlog > 500;
    if (slow != (read(health_.recorder.disk_slow) != 0)) {
      if (slow) {
        rings_.recorder_notices.post(NoticeLevel::kError,
                                     "recorder: the disk is not keeping up: its rings are %.0f %% full (they hold %.1f s); "
                                     "what does not fit is dropped and counted",
                                     static_cast<double>(backlog) / 10.0, rig_.daemon.recorder_backlog_s);
      } else {
        rings_.recorder_notices.post(NoticeLevel::kInfo, "recorder: the disk keeps up again (rings %.0f %% full)",
                                     static_cast<double>(backlog) / 10.0);
      }
    }
    health_.recorder.disk_slow.store(slow ? 1 : 0);
    std::size_t n = 0;
    try {
      n = drain(4096);
    if (n > 0 && read(health_.recorder.oldest_unsynced_host_ns) == 0) {
      health_.recorder.oldest_unsynced_host_ns.store(static_cast<std::uint64_t>(now));
    }
      if (writer_ && now - last_sync_ns_ >= static_cast<HostNs>(rig_.daemon.fsync_period_ms) * 1'000'000) {
        writer_->sync();
        last_sync_ns_ = now;
        health_.recorder.last_fsync_host_ns.store(static_cast<std::uint64_t>(now));
        health_.recorder.oldest_unsynced_host_ns.store(0);
      }
      check_disk(now);
    } catch (const std::exception& e) {
      fail(std::string("write failed, session ended: ") + e.what());
    }
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (writer_) {
    try {
      stop_session(0, "daemon stopping");
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
}

}  // namespace armap::daemon
