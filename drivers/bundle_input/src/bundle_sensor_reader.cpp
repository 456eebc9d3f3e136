#include "armap/bundle_input/bundle_sensor_reader.hpp"

#include "lidar_input_helpers.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <variant>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle_input/lidar_datagram_router.hpp"
#include "armap/timeserver/can_log_frames.hpp"
#include "armap/timeserver/ts_codec.hpp"
#include "armap/xsens/imu_sample_from_mtdata2.hpp"
#include "armap/xsens/message_ids.hpp"
#include "armap/xsens/mtdata2_parser.hpp"

namespace armap::bundle_input {
namespace {

bundle::BundleOpenOptions open_options(const BundleInputOptions& o) {
  bundle::BundleOpenOptions b;
  b.rig_path = o.rig_path;
  b.streams = bundle::kAllStreams & ~bundle::kLidarStream;  // lidar.pcap comes through net::PcapSource
  return b;
}

clock::ImuSampleClockParams clock_params(const BundleInputOptions& o, const config::RigConfig& rig) {
  clock::ImuSampleClockParams p = o.imu_clock;
  p.sample_time_fine_hz = static_cast<double>(rig.imu.sample_time_fine_hz);
  return p;
}

}  // namespace

BundleSensorReader::BundleSensorReader(const std::string& bundle_dir, const BundleInputOptions& options)
    : reader_(bundle_dir, open_options(options)),
      pps_(reader_.rig().time_server.imu_pulse_hz),
      pulse_tst_(reader_.rig().time_server.imu_pulse_hz),
      imu_clock_(clock_params(options, reader_.rig())),
      q_base_imu_(reader_.rig().imu.T_base_imu.rotation()) {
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
}

BundleSensorReader::~BundleSensorReader() = default;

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
  ++stats_.can.frames;
  const timeserver::TsIds& ids = reader_.rig().time_server.ids;
  timeserver::LoggedCanFrame logged;
  if (!timeserver::from_can_log_record(r.can, ids, logged, nullptr)) {
    ++stats_.can.decode_errors;
    return;
  }
  const timeserver::TsDecodeResult d = timeserver::decode_ts_frame(logged.frame, ids);
  if (!d.ok()) {
    ++stats_.can.decode_errors;
    return;
  }
  if (const auto* pps = std::get_if<timeserver::PpsEvent>(&d.message)) {
    ++stats_.can.pps;
    pps_.on_pps(*pps, r.host_ns);
  } else if (const auto* pulse = std::get_if<timeserver::ImuPulseEvent>(&d.message)) {
    ++stats_.can.pulses;
    // Unwrapped from the first pulse the way BundleReader's pairing counts (imu_pulse_pairing.hpp).
    const std::uint64_t seq = pulse_seq_unwrap_.unwrap(pulse->sequence);
    if (const auto tst = pps_.on_imu_pulse(*pulse, r.host_ns)) {
      pulse_tst_.add(seq, *tst);
    } else {
      ++stats_.can.pulses_undated;
    }
  } else {
    ++stats_.can.other;
  }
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
  const auto pulse = pulse_tst_.tst_of(r.imu.pulse_seq);
  if (!pulse) {
    ++s.undated;
    return;
  }
  if (!pulse->dated) ++s.pulse_by_sequence;
  const std::uint64_t repeats_before = imu_clock_.stats().repeats;
  const auto tst = imu_clock_.stamp(pulse->tst_us, sample.sample_time_fine);
  if (!tst) {
    if (imu_clock_.stats().repeats > repeats_before) {
      ++s.repeats;
    } else {
      ++s.rejected;
    }
    return;
  }
  sample.tst_us = *tst;
  // The IMU's vectors into the base frame; the AHRS orientation R_earth_imu becomes R_earth_base.
  // No lever arm: rig.md puts the base origin at the IMU (T_base_imu's translation is 0 there).
  sample.gyro_rad_s = q_base_imu_ * sample.gyro_rad_s;
  sample.accel_m_s2 = q_base_imu_ * sample.accel_m_s2;
  sample.orientation = (sample.orientation * q_base_imu_.conjugate()).normalized();
  ++s.stamped;
  queue_captures_up_to(sample.tst_us, r.host_ns);
  SensorEvent e;
  e.kind = SensorEvent::Kind::kImu;
  e.host_ns = r.host_ns;
  e.imu = sample;
  e.imu_stamp_uncertainty_us = imu_clock_.uncertainty_us();
  ready_.push_back(std::move(e));
}

void BundleSensorReader::refresh_stats() {
  for (std::size_t i = 0; i < stats_.lidars.size(); ++i) {
    detail::copy_lidar_stats(router_->stream(i), stats_.lidars[i]);
  }
  stats_.lidar_unknown_datagrams = lidar_source_->stats().unmatched;
  stats_.imu_clock = imu_clock_.stats();
  stats_.pps = pps_.stats();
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
