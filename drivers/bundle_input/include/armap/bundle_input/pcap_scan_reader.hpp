// One lidar's rotations from a bare pcap file (a capture made with tcpdump or Wireshark, or a
// bundle's lidar.pcap without the rest of the bundle), as the same SensorEvent (kind kScan) that
// BundleSensorReader emits, so the odometry front end runs on it unchanged:
//
//   pcap -> net::PcapSource (datagrams on the lidar's MSOP / DIFOP port, any address)
//        -> LidarDatagramRouter -> Rs16Stream -> Scan in the lidar frame, lidar_id = options.lidar_index
//
// There is no time server in a bare pcap: the scans are stamped with whatever time Rs16Stream
// gives (the lidar's own clock, free-running when it is not synced; see scan_info and
// clock_status()). host_ns is the pcap record time of the datagram that completed the scan (the
// last datagram's for the scans closed at the end). Frames that are not UDP, and datagrams on
// other ports, are counted, never decoded. A pcap that cannot be opened or is corrupt mid-file is
// an io::IoError from PcapReader.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include "armap/config/rig_config.hpp"
#include "armap/bundle_input/bundle_sensor_reader.hpp"
#include "armap/bundle_input/lidar_datagram_router.hpp"
#include "armap/bundle_input/lidar_recording.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/robosense/rs16_stream.hpp"

namespace armap::bundle_input {

namespace detail {
class DatagramCursor;
class PcapProgress;
}  // namespace detail

struct PcapScanOptions {
  int lidar_index = 0;       // which rig lidar the pcap holds (its id in the scans)
  LidarOverrides overrides;  // of rig.lidars[lidar_index]: the unit's ports, the scan cut
  bool allow_nominal_angles = false;
};

struct PcapScanStats {
  LidarInputStats lidar;
  std::uint64_t frames = 0;           // pcap records read
  std::uint64_t not_udp = 0;          // records that are not one whole IPv4/UDP datagram
  std::uint64_t other_datagrams = 0;  // UDP on neither of the lidar's ports
  std::uint64_t truncated_tail_bytes = 0;  // tail.bytes
  io::DroppedTail tail;                    // what the pcap reader dropped after its last record
};

class PcapScanReader {
 public:
  // std::invalid_argument for a lidar_index outside the rig or bad overrides (apply_lidar_overrides);
  // io::IoError if the pcap cannot be opened.
  PcapScanReader(const std::string& pcap_path, const config::RigConfig& rig, const PcapScanOptions& options = {});
  ~PcapScanReader();
  PcapScanReader(const PcapScanReader&) = delete;
  PcapScanReader& operator=(const PcapScanReader&) = delete;

  // The rig as given, with the chosen lidar's overrides applied.
  const config::RigConfig& rig() const { return rig_; }
  // The next scan; false at the end (the last open rotation is closed and emitted first).
  bool next(SensorEvent& out);
  // 0..1: bytes of the pcap read over its size.
  double progress() const;
  const PcapScanStats& stats() const { return stats_; }
  const robosense::Rs16Stream& stream() const { return router_->stream(lidar_); }

 private:
  void take_scans(HostNs host_ns);
  void refresh_stats();

  config::RigConfig rig_;
  std::size_t lidar_;
  std::unique_ptr<net::PcapSource> source_;
  std::unique_ptr<LidarDatagramRouter> router_;
  std::unique_ptr<detail::DatagramCursor> datagrams_;
  std::unique_ptr<detail::PcapProgress> progress_;
  std::deque<SensorEvent> ready_;
  HostNs last_host_ns_ = 0;
  bool finished_ = false;
  PcapScanStats stats_;
};

}  // namespace armap::bundle_input
