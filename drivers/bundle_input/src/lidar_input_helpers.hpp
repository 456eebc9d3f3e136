// What BundleSensorReader and PcapScanReader share: datagrams one at a time from a pcap, reading
// progress through it, and the lidar counters they report. Private to the library.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>

#include "armap/bundle_input/bundle_sensor_reader.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/robosense/rs16_stream.hpp"

namespace armap::bundle_input::detail {

// One datagram at a time from a PcapSource's batches.
class DatagramCursor {
 public:
  explicit DatagramCursor(net::PcapSource& source) : source_(source) {}
  // The next datagram, nullptr at the end of the file (a corrupt record throws, from the source).
  const net::Datagram* peek() {
    if (next_ == batch_.size()) {
      next_ = 0;
      source_.next(batch_);
    }
    return next_ < batch_.size() ? &batch_[next_] : nullptr;
  }
  void pop() { ++next_; }

 private:
  net::PcapSource& source_;
  net::DatagramBatch batch_;
  std::size_t next_ = 0;
};

// Fraction of a pcap file read: what the source consumed over the file's size.
class PcapProgress {
 public:
  explicit PcapProgress(const std::string& pcap) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(pcap, ec);
    size_bytes_ = ec ? 0 : static_cast<std::uint64_t>(size);
  }
  double fraction(const net::PcapSource& source, bool finished) const {
    if (finished) return 1.0;
    if (size_bytes_ == 0) return 0.0;
    return std::min(1.0, static_cast<double>(source.file_bytes_read()) / static_cast<double>(size_bytes_));
  }

 private:
  std::uint64_t size_bytes_ = 0;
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
