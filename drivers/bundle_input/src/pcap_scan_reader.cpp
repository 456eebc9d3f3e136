#include "armap/bundle_input/pcap_scan_reader.hpp"

#include "lidar_input_helpers.hpp"

namespace armap::bundle_input {
namespace {

config::RigConfig with_overrides(config::RigConfig rig, const PcapScanOptions& o) {
  apply_lidar_overrides(rig, o.lidar_index, o.overrides);
  return rig;
}

robosense::Rs16StreamOptions stream_options(const PcapScanOptions& o) {
  robosense::Rs16StreamOptions s;
  s.allow_nominal_angles = o.allow_nominal_angles;
  return s;
}

}  // namespace

PcapScanReader::PcapScanReader(const std::string& pcap_path, const config::RigConfig& rig,
                               const PcapScanOptions& options)
    : rig_(with_overrides(rig, options)), lidar_(static_cast<std::size_t>(options.lidar_index)) {
  source_ = std::make_unique<net::PcapSource>(pcap_path,
                                              lidar_pcap_options(rig_, LidarMatch::kPortOnly, options.lidar_index));
  router_ = std::make_unique<LidarDatagramRouter>(rig_, source_->bindings(), stream_options(options));
  datagrams_ = std::make_unique<detail::DatagramCursor>(*source_);
  progress_ = std::make_unique<detail::PcapProgress>(pcap_path);
}

PcapScanReader::~PcapScanReader() = default;

double PcapScanReader::progress() const { return progress_->fraction(*source_, finished_); }

void PcapScanReader::take_scans(HostNs host_ns) {
  robosense::Rs16Stream& stream = router_->stream(lidar_);
  while (stream.scans_ready() > 0) {
    SensorEvent e;
    e.kind = SensorEvent::Kind::kScan;
    e.host_ns = host_ns;
    if (!stream.take_scan(e.scan, &e.scan_info)) break;
    e.scan.lidar_id = static_cast<std::uint8_t>(lidar_);
    ready_.push_back(std::move(e));
  }
}

void PcapScanReader::refresh_stats() {
  detail::copy_lidar_stats(router_->stream(lidar_), stats_.lidar);
  const net::PcapSourceStats& s = source_->stats();
  stats_.frames = s.records;
  stats_.not_udp = s.not_udp;
  stats_.other_datagrams = s.unmatched;
  stats_.truncated_tail_bytes = source_->truncated_tail_bytes();
  stats_.tail = source_->tail();
}

bool PcapScanReader::next(SensorEvent& out) {
  while (ready_.empty()) {
    if (finished_) return false;
    if (const net::Datagram* d = datagrams_->peek()) {
      last_host_ns_ = d->host_ns;
      router_->route(*d);
      datagrams_->pop();
      take_scans(last_host_ns_);
    } else {
      finished_ = true;
      router_->finish();
      take_scans(last_host_ns_);
    }
    refresh_stats();
  }
  out = std::move(ready_.front());
  ready_.pop_front();
  return true;
}

}  // namespace armap::bundle_input
