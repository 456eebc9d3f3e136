#include "armap/drivers/bundle_input/pcap_scan_reader.hpp"

#include "lidar_input_helpers.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "armap/drivers/robosense/lidar_datagram.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::bundle_input {
namespace {

// pcap record header (16 bytes) + the captured frame: what a record costs in the file, for progress().

std::uint16_t checked_port(int port, const char* what) {
  if (port < 1 || port > 65535)
    throw std::invalid_argument(std::string("PcapScanReader: ") + what + " outside 1..65535");
  return static_cast<std::uint16_t>(port);
}

config::RigConfig with_ports(config::RigConfig rig, const PcapScanOptions& o) {
  if (o.lidar_index < 0 || static_cast<std::size_t>(o.lidar_index) >= rig.lidars.size()) {
    throw std::invalid_argument("PcapScanReader: lidar_index " + std::to_string(o.lidar_index) + " but the rig " +
                                rig.source_name + " has " + std::to_string(rig.lidars.size()) + " lidars");
  }
  config::LidarConfig& l = rig.lidars[static_cast<std::size_t>(o.lidar_index)];
  if (o.msop_port != -1) l.msop_port = checked_port(o.msop_port, "msop_port");
  if (o.difop_port != -1) l.difop_port = checked_port(o.difop_port, "difop_port");
  if (l.msop_port == l.difop_port) throw std::invalid_argument("PcapScanReader: MSOP and DIFOP ports are equal");
  return rig;
}

}  // namespace

PcapScanReader::PcapScanReader(const std::string& pcap_path, const config::RigConfig& rig,
                               const PcapScanOptions& options)
    : rig_(with_ports(rig, options)), options_(options), pcap_(pcap_path) {
  robosense::Rs16StreamOptions stream_options;
  stream_options.allow_nominal_angles = options.allow_nominal_angles;
  const auto index = static_cast<std::size_t>(options.lidar_index);
  progress_ = std::make_unique<detail::PcapProgress>(pcap_path);
  stream_ =
      std::make_unique<robosense::Rs16Stream>(rig_.lidars[index], static_cast<std::uint8_t>(index), stream_options);
}

PcapScanReader::~PcapScanReader() = default;

double PcapScanReader::progress() const { return progress_->fraction(finished_); }

void PcapScanReader::take_scans(HostNs host_ns) {
  while (stream_->scans_ready() > 0) {
    SensorEvent e;
    e.kind = SensorEvent::Kind::kScan;
    e.host_ns = host_ns;
    if (!stream_->take_scan(e.scan, &e.scan_info)) break;
    e.scan.lidar_id = static_cast<std::uint8_t>(options_.lidar_index);
    ready_.push_back(std::move(e));
  }
}

void PcapScanReader::refresh_stats() {
  detail::copy_lidar_stats(*stream_, stats_.lidar);
  stats_.truncated_tail_bytes = pcap_.truncated_tail_bytes();
  stats_.tail = pcap_.tail();
}

bool PcapScanReader::next(SensorEvent& out) {
  const config::LidarConfig& lidar = rig_.lidars[static_cast<std::size_t>(options_.lidar_index)];
  while (ready_.empty()) {
    if (finished_) return false;
    if (pcap_.next(record_)) {
      ++stats_.frames;
      progress_->add_record(record_.data.size());
      io::UdpView udp;
      if (!io::parse_udp_frame(record_.data, pcap_.linktype(), udp, nullptr)) {
        ++stats_.not_udp;
        continue;
      }
      switch (robosense::classify_lidar_datagram(udp, lidar)) {
        case robosense::LidarDatagramKind::kMsop:
          stream_->on_msop(udp.payload);
          break;
        case robosense::LidarDatagramKind::kDifop:
          stream_->on_difop(udp.payload);
          break;
        case robosense::LidarDatagramKind::kOther:
          ++stats_.other_datagrams;
          continue;
      }
      take_scans(record_.host_ns);
    } else {
      finished_ = true;
      stream_->finish();
      take_scans(record_.host_ns);
    }
    refresh_stats();
  }
  out = std::move(ready_.front());
  ready_.pop_front();
  return true;
}

}  // namespace armap::bundle_input
