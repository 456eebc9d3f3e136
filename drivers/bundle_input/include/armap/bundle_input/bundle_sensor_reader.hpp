// A capture bundle read through the real drivers, as the typed samples the odometry consumes and
// in the order the daemon would see them (BundleReader's host-time order):
//
//   lidar.pcap -> net::PcapSource -> LidarDatagramRouter (sender and port) -> Rs16Stream per
//                 lidar -> Scan in its lidar frame, merged with the rest in host-time order
//   can.log    -> decode_ts_frame -> PpsOffsetResolver -> pulse TST by unwrapped sequence
//   imu.xbus   -> parse_mtdata2 + imu_sample_from_mtdata2 -> pulse TST of its paired pulse
//              -> ImuSampleClock (sample TST) -> rotated into the base frame (rig.imu.T_base_imu)
//   captures.jsonl -> CaptureEvent, emitted before the first sample stamped at or after it
//
// A scan closed by packet loss is still emitted, flagged (Scan::complete, lost_packets): the
// odometry decides. A stream cut mid-record reads to its last whole record. A bundle without
// imu.xbus or can.log is refused (std::runtime_error from BundleReader, naming the file): the
// odometry needs the IMU, and IMU samples cannot be stamped without the pulses.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/clock/imu_sample_clock.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/types/capture_event.hpp"
#include "armap/types/imu_sample.hpp"
#include "armap/types/scan.hpp"
#include "armap/bundle_input/sensor_stamper.hpp"
#include "armap/net/datagram.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/robosense/rs16_stream.hpp"

namespace armap::bundle_input {

class LidarDatagramRouter;

namespace detail {
class DatagramCursor;
class PcapProgress;
}  // namespace detail

struct BundleInputOptions {
  std::string rig_path;  // overrides the rig in manifest.json
  bool allow_nominal_angles = false;
  clock::ImuSampleClockParams imu_clock;  // sample_time_fine_hz is taken from the rig
};

struct SensorEvent {
  enum class Kind : std::uint8_t { kScan, kImu, kCapture };
  Kind kind = Kind::kScan;
  HostNs host_ns = 0;
  Scan scan;                            // kScan: one lidar's rotation in its lidar frame, lidar_id = rig index
  robosense::ScanInfo scan_info;        // kScan
  ImuSample imu;                        // kImu: TST-stamped, gyro/accel/orientation in the base frame
  double imu_stamp_uncertainty_us = 0;  // kImu: ImuSampleClock::uncertainty_us() for this sample
  CaptureEvent capture;                 // kCapture
};

struct LidarInputStats {
  std::uint64_t scans_complete = 0, scans_incomplete = 0, points = 0;
  std::uint64_t msop_accepted = 0, msop_rejected = 0, difop_accepted = 0, difop_rejected = 0;
  std::uint64_t lost_packets = 0, nominal_angle_packets = 0, dropped_scans = 0;
  std::uint64_t reordered_packets = 0, duplicate_packets = 0, late_packets = 0;  // Rs16Counters
  bool using_nominal_angles = false;
};

struct ImuInputStats {
  std::uint64_t records = 0;                           // imu.xbus messages of any kind
  std::uint64_t not_mtdata2 = 0;                       // other message ids
  std::uint64_t unpaired = 0;                          // no pulse found for it (BundleReader)
  std::uint64_t undated = 0;                           // its pulse has no TST (before the first TS_PPS)
  std::uint64_t pulse_by_sequence = 0;                 // pulse frame lost: TST from a dated neighbour
  std::uint64_t parse_errors = 0;                      // parse_mtdata2 refused it
  std::uint64_t missing_fields = 0;                    // lacks a field the rig needs, or not ENU
  std::uint64_t stamped = 0;                           // emitted
  std::uint64_t repeats = 0;                           // same sample as the previous message (not emitted)
  std::uint64_t rejected = 0;                          // the clock refused its pulse TST (not after the previous)
  std::uint64_t garbage_bytes = 0, bad_checksums = 0;  // from the Xbus framer (at the end)
};

struct BundleInputStats {
  std::vector<LidarInputStats> lidars;        // rig order
  std::uint64_t lidar_unknown_datagrams = 0;  // addresses of no rig lidar
  ImuInputStats imu;
  CanInputStats can;
  clock::ImuClockStats imu_clock;
  timeserver::PpsOffsetStats pps;
  std::uint64_t captures = 0;
};

class BundleSensorReader {
 public:
  explicit BundleSensorReader(const std::string& bundle_dir, const BundleInputOptions& options = {});
  ~BundleSensorReader();
  BundleSensorReader(const BundleSensorReader&) = delete;
  BundleSensorReader& operator=(const BundleSensorReader&) = delete;

  const config::RigConfig& rig() const { return reader_.rig(); }
  // false at the end: every stream drained, the open scans finished.
  bool next(SensorEvent& out);
  const BundleInputStats& stats() const { return stats_; }
  // 0..1: bytes of lidar.pcap read over its size.
  double progress() const;
  // What each stream dropped at its tail, described ("can.log: 65,536 bytes after the last
  // complete line dropped (zero-filled)"); complete once next() returned false.
  std::vector<std::string> dropped_tails() const;
  std::vector<bundle::StreamTail> tails() const;
  // What the bundle reader tolerated (manifest under --rig, capture log), one sentence each.
  std::vector<std::string> warnings() const;  // the bundle reader's, then this reader's own

 private:
  std::vector<std::string> own_warnings_;  // a missing imu.xbus
  void on_lidar(const net::Datagram& d);
  void on_can(const bundle::BundleRecord& r);
  void on_imu(const bundle::BundleRecord& r);
  void take_scans(std::size_t lidar, HostNs host_ns);
  void queue_captures_up_to(TstUs tst_us, HostNs host_ns);
  void refresh_stats();

  bundle::BundleReader reader_;  // can.log and imu.xbus, merged
  bundle::BundleRecord record_;
  bool have_record_ = false;  // record_ is the next of those two streams, not yet handled
  std::unique_ptr<net::PcapSource> lidar_source_;
  std::unique_ptr<LidarDatagramRouter> router_;
  std::unique_ptr<detail::DatagramCursor> datagrams_;
  HostNs last_host_ns_ = 0;  // of the latest record or datagram handled
  SensorStamper stamper_;
  std::uint64_t can_unreadable_ = 0;  // can.log lines that are no frame of the bus
  std::deque<SensorEvent> ready_;
  std::vector<CaptureEvent> captures_;  // TST order
  std::size_t next_capture_ = 0;
  bool finished_ = false;
  std::unique_ptr<detail::PcapProgress> progress_;
  BundleInputStats stats_;
};

}  // namespace armap::bundle_input
