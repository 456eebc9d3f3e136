#include "armap/bundle_input/bundle_sensor_reader.hpp"

#include "lidar_input_helpers.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <variant>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle_input/lidar_datagram_router.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/xsens/imu_sample_from_mtdata2.hpp"
#include "armap/xsens/message_ids.hpp"
#include "armap/xsens/mtdata2_parser.hpp"

namespace armap::bundle_input {
namespace {

// A bundle whose imu.xbus is gone (deleted, or from a rig whose IMU was unplugged before the
// recorder created its files) still holds a walk: it is read without IMU samples, and said so,
// rather than refused (issue 10, "a bundle without IMU"). The lidar and CAN streams stay required.
bundle::BundleOpenOptions open_options(const std::string& dir, const BundleInputOptions& o) {
  bundle::BundleOpenOptions b;
  b.rig_path = o.rig_path;
  b.streams = bundle::kAllStreams & ~bundle::kLidarStream;  // lidar.pcap comes through net::PcapSource
  if (std::filesystem::is_directory(dir) && !std::filesystem::exists(std::filesystem::path(dir) / bundle::kImuXbus)) {
    b.streams &= ~bundle::kImuStream;
  }
  return b;
}

}  // namespace

BundleSensorReader::BundleSensorReader(const std::string& bundle_dir, const BundleInputOptions& options)
    : reader_(bundle_dir, open_options(bundle_dir, options)),
      stamper_(reader_.rig(), options.imu_clock) {
  const config::RigConfig& rig = reader_.rig();
  const std::string pcap = (std::filesystem::path(bundle_dir) / bundle::kLidarPcap).string();
  lidar_source_ = std::make_unique<net::PcapSource>(pcap, lidar_pcap_options(rig, LidarMatch::kSenderAndPort));
  robosense::Rs16StreamOptions lidar_options;
  lidar_options.allow_nominal_angles = options.allow_nominal_angles;
  router_ = std::make_unique<LidarDatagramRouter>(rig, lidar_source_->bindings(), lidar_options);
  datagrams_ = std::make_unique<detail::DatagramCursor>(*lidar_source_);
  stats_.lidars.resize(rig.lidars.size());
  captures_ = reader_.captures();
  std::stable_sort(captures_.begin(), captures_.end(),
                   [](const CaptureEvent& a, const CaptureEvent& b) { return a.tst_us < b.tst_us; });
  progress_ = std::make_unique<detail::PcapProgress>(pcap);
  if (!std::filesystem::exists(std::filesystem::path(bundle_dir) / bundle::kImuXbus)) {
    own_warnings_.push_back(std::string(bundle::kImuXbus) + " is missing: no IMU samples, the lidars alone");
  }
}

BundleSensorReader::~BundleSensorReader() = default;

std::vector<std::string> BundleSensorReader::warnings() const {
  std::vector<std::string> out = reader_.warnings();
  out.insert(out.end(), own_warnings_.begin(), own_warnings_.end());
  return out;
}

std::vector<bundle::StreamTail> BundleSensorReader::tails() const {
  std::vector<bundle::StreamTail> out = reader_.tails();
  const io::DroppedTail& t = lidar_source_->tail();
  out.insert(out.begin(), {bundle::kLidarPcap, lidar_source_->stats().records, t.bytes, t, "record"});
  return out;
}

std::vector<std::string> BundleSensorReader::dropped_tails() const {
  std::vector<std::string> out;
  for (const bundle::StreamTail& t : tails()) {
    if (!t.tail.empty()) out.push_back(t.describe());
  }
  return out;
}

double BundleSensorReader::progress() const { return progress_->fraction(*lidar_source_, finished_); }

void BundleSensorReader::take_scans(std::size_t lidar, HostNs host_ns) {
  robosense::Rs16Stream& stream = router_->stream(lidar);
  while (stream.scans_ready() > 0) {
    SensorEvent e;
    e.kind = SensorEvent::Kind::kScan;
    e.host_ns = host_ns;
    if (!stream.take_scan(e.scan, &e.scan_info)) break;
    e.scan.lidar_id = static_cast<std::uint8_t>(lidar);
    queue_captures_up_to(e.scan.stamp_tst_us, host_ns);
    ready_.push_back(std::move(e));
  }
}

// A capture goes out before the first sample stamped at or after its shutter time, so a consumer
// that keeps its pose estimate up to date can interpolate it once the next sample arrives.
void BundleSensorReader::queue_captures_up_to(TstUs tst_us, HostNs host_ns) {
  while (next_capture_ < captures_.size() && captures_[next_capture_].tst_us <= tst_us) {
    SensorEvent e;
    e.kind = SensorEvent::Kind::kCapture;
    e.host_ns = host_ns;
    e.capture = captures_[next_capture_++];
    ++stats_.captures;
    ready_.push_back(std::move(e));
  }
}

void BundleSensorReader::on_lidar(const net::Datagram& d) {
  const int lidar = router_->route(d).lidar;
  if (lidar >= 0) take_scans(static_cast<std::size_t>(lidar), d.host_ns);
}

void BundleSensorReader::on_can(const bundle::BundleRecord& r) {
  timeserver::LoggedCanFrame logged;
  if (!timeserver::from_can_log_record(r.can, reader_.rig().time_server.ids, logged, nullptr)) {
    ++can_unreadable_;
    return;
  }
  stamper_.on_can_frame(logged.frame, r.host_ns);
}

void BundleSensorReader::on_imu(const bundle::BundleRecord& r) {
  ImuInputStats& s = stats_.imu;
  ++s.records;
  if (r.imu.message.mid != xsens::mid::kMtData2) {
    ++s.not_mtdata2;
    return;
  }
  if (!r.imu.paired) {
    ++s.unpaired;
    return;
  }
  xsens::Mtdata2Values values;
  if (!xsens::parse_mtdata2(r.imu.message.payload, values).ok()) {
    ++s.parse_errors;
    return;
  }
  ImuSample sample;
  if (!xsens::imu_sample_from_mtdata2(values, r.host_ns, sample).ok()) {
    ++s.missing_fields;
    return;
  }
  const std::optional<ImuSample> stamped = stamper_.stamp_imu(sample, r.imu.pulse_seq);
  if (!stamped) return;
  sample = *stamped;
  queue_captures_up_to(sample.tst_us, r.host_ns);
  SensorEvent e;
  e.kind = SensorEvent::Kind::kImu;
  e.host_ns = r.host_ns;
  e.imu = sample;
  e.imu_stamp_uncertainty_us = stamper_.imu_stamp_uncertainty_us();
  ready_.push_back(std::move(e));
}

void BundleSensorReader::refresh_stats() {
  for (std::size_t i = 0; i < stats_.lidars.size(); ++i) {
    detail::copy_lidar_stats(router_->stream(i), stats_.lidars[i]);
  }
  stats_.lidar_unknown_datagrams = lidar_source_->stats().unmatched;
  stats_.imu_clock = stamper_.imu_clock_stats();
  stats_.pps = stamper_.pps_stats();
  stats_.can = stamper_.can_stats();
  // A line that is no CAN frame at all counts as a frame that did not decode, as before.
  stats_.can.frames += can_unreadable_;
  stats_.can.decode_errors += can_unreadable_;
  const ImuStampStats& stamp = stamper_.imu_stats();
  stats_.imu.undated = stamp.undated;
  stats_.imu.pulse_by_sequence = stamp.pulse_by_sequence;
  stats_.imu.stamped = stamp.stamped;
  stats_.imu.repeats = stamp.repeats;
  stats_.imu.rejected = stamp.rejected;
  stats_.imu.garbage_bytes = reader_.imu_garbage_bytes();
  stats_.imu.bad_checksums = reader_.imu_bad_checksums();
}

bool BundleSensorReader::next(SensorEvent& out) {
  while (ready_.empty()) {
    if (finished_) return false;
    if (!have_record_) have_record_ = reader_.next(record_);
    // BundleReader's order: on equal host times CAN and IMU records go before lidar datagrams.
    const net::Datagram* d = datagrams_->peek();
    if (d != nullptr && (!have_record_ || d->host_ns < record_.host_ns)) {
      last_host_ns_ = d->host_ns;
      on_lidar(*d);
      datagrams_->pop();
    } else if (have_record_) {
      have_record_ = false;
      last_host_ns_ = record_.host_ns;
      switch (record_.kind) {
        case bundle::StreamKind::kLidar:
          break;  // not read (lidar.pcap comes through the router)
        case bundle::StreamKind::kCan:
          on_can(record_);
          break;
        case bundle::StreamKind::kImu:
          on_imu(record_);
          break;
      }
    } else {
      finished_ = true;
      router_->finish();
      for (std::size_t i = 0; i < stats_.lidars.size(); ++i) take_scans(i, last_host_ns_);
      // Captures after the last sample still go out, at the end.
      queue_captures_up_to(std::numeric_limits<TstUs>::max(), last_host_ns_);
    }
    refresh_stats();
  }
  out = std::move(ready_.front());
  ready_.pop_front();
  return true;
}

}  // namespace armap::bundle_input
