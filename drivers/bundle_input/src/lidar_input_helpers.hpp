// What BundleSensorReader and PcapScanReader share: reading progress through a pcap file and the
// lidar counters they report. Private to the library.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>

#include "armap/drivers/bundle_input/bundle_sensor_reader.hpp"
#include "armap/drivers/robosense/rs16_stream.hpp"

namespace armap::bundle_input::detail {

// Fraction of a pcap file read, counted from the records handed out (the readers do not see file
// offsets). 24 bytes of global header, 16 per record header.
class PcapProgress {
 public:
  static constexpr std::uint64_t kGlobalHeaderBytes = 24;
  static constexpr std::uint64_t kRecordHeaderBytes = 16;

  explicit PcapProgress(const std::filesystem::path& pcap) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(pcap, ec);
    size_bytes_ = ec ? 0 : static_cast<std::uint64_t>(size);
  }
  void add_record(std::uint64_t captured_bytes) { read_bytes_ += kRecordHeaderBytes + captured_bytes; }
  double fraction(bool finished) const {
    if (finished) return 1.0;
    if (size_bytes_ == 0) return 0.0;
    return std::min(1.0, static_cast<double>(read_bytes_) / static_cast<double>(size_bytes_));
  }

 private:
  std::uint64_t size_bytes_ = 0;
  std::uint64_t read_bytes_ = kGlobalHeaderBytes;
};

inline void copy_lidar_stats(const robosense::Rs16Stream& stream, LidarInputStats& l) {
  const robosense::Rs16Counters& c = stream.counters();
  l.scans_complete = c.scans_complete;
  l.scans_incomplete = c.scans_incomplete;
  l.points = c.points;
  l.msop_accepted = c.msop_accepted;
  l.msop_rejected = c.msop_rejected_total();
  l.difop_accepted = c.difop_accepted;
  l.difop_rejected = c.difop_rejected_total();
  l.lost_packets = c.lost_packets;
  l.reordered_packets = c.reordered_packets;
  l.duplicate_packets = c.duplicate_packets;
  l.late_packets = c.late_packets;
  l.nominal_angle_packets = c.nominal_angle_packets;
  l.dropped_scans = stream.dropped_scans();
  l.using_nominal_angles = stream.using_nominal_angles();
}

}  // namespace armap::bundle_input::detail
