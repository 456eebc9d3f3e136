#include "armap/robosense/rs16_stream.hpp"

#include <numeric>

#include "armap/robosense/rs16_protocol.hpp"

namespace armap::robosense {

std::uint64_t Rs16Counters::msop_rejected_total() const {
  return std::accumulate(msop_rejected.begin(), msop_rejected.end(), std::uint64_t{0});
}
std::uint64_t Rs16Counters::difop_rejected_total() const {
  return std::accumulate(difop_rejected.begin(), difop_rejected.end(), std::uint64_t{0});
}

namespace {

MsopDecoderConfig decoder_config(const config::LidarConfig& lidar, std::uint8_t lidar_id) {
  MsopDecoderConfig c;
  c.return_mode = lidar.return_mode;
  c.rpm = lidar.rpm;
  c.range_min_m = lidar.range_min_m;
  c.range_max_m = lidar.range_max_m;
  c.lidar_id = lidar_id;
  return c;
}

}  // namespace

Rs16Stream::Rs16Stream(const config::LidarConfig& lidar, std::uint8_t lidar_id, const Rs16StreamOptions& options)
    : lidar_(lidar),
      options_(options),
      decoder_(decoder_config(lidar, lidar_id), Rs16Calibration{}),
      assembler_(ScanAssemblerConfig{lidar_id, lidar.scan_cut_azimuth_rad, lidar.rpm}) {}

Rs16Calibration Rs16Stream::nominal_calibration(double distance_lsb_m) const {
  return make_calibration(lidar_.nominal_vertical_angles_rad, distance_lsb_m, AngleSource::kNominal);
}

MsopCheck Rs16Stream::on_msop(std::span<const std::uint8_t> payload) {
  MsopPacket packet;
  const MsopCheck check = decoder_.inspect(payload, packet);
  if (!check.ok()) {
    ++counters_.msop_rejected[static_cast<std::size_t>(check.status)];
    return check;
  }
  if (decoder_.calibration().source == AngleSource::kNone) {
    if (!options_.allow_nominal_angles) {
      ++counters_.msop_rejected[static_cast<std::size_t>(MsopStatus::kWaitingForDifop)];
      return {MsopStatus::kWaitingForDifop, 0};
    }
    decoder_.set_calibration(nominal_calibration(0.005));
  }
  ++counters_.msop_accepted;
  reorder_.push(packet);
  drain_reorder();
  return check;
}

void Rs16Stream::drain_reorder() {
  while (const MsopPacket* p = reorder_.next()) assemble(*p);
  const MsopReorderBuffer::Counters& r = reorder_.counters();
  counters_.reordered_packets = r.reordered;
  counters_.duplicate_packets = r.duplicates;
  counters_.late_packets = r.late;
}

void Rs16Stream::assemble(const MsopPacket& packet) {
  const double packet_us = decoder_.block_duration_ns() * kBlocksPerPacket / 1000.0;
  const SequenceStep step = sequence_.observe(packet.header.sequence, packet.header.tst_us, packet_us);
  counters_.lost_packets += step.lost;
  counters_.sequence_resets += step.reset ? 1 : 0;
  last_header_year_ = packet.header.year;
  const bool nominal = decoder_.calibration().source == AngleSource::kNominal;
  counters_.nominal_angle_packets += nominal ? 1 : 0;
  assembler_.push(decoder_, packet, PacketContext{step.lost, step.reset, nominal});
}

DifopCheck Rs16Stream::on_difop(std::span<const std::uint8_t> payload) {
  const DifopCheck check = parse_difop(payload, scratch_difop_);
  if (!check.ok()) {
    ++counters_.difop_rejected[static_cast<std::size_t>(check.status)];
    return check;
  }
  ++counters_.difop_accepted;
  const DifopInfo& d = scratch_difop_;
  return_mode_mismatch_ = return_mode_mismatch_ || d.return_mode != lidar_.return_mode;
  port_mismatch_ = port_mismatch_ || d.msop_port != lidar_.msop_port || d.difop_port != lidar_.difop_port;
  if (d.return_mode != decoder_.config().return_mode) {
    // The packet layout changes: never mix the two in one scan. Held packets go first, decoded
    // in the layout they were sent with.
    reorder_.flush();
    drain_reorder();
    assembler_.finish();
    sequence_.reset();
    decoder_.set_return_mode(d.return_mode);
  }
  decoder_.set_rpm(d.rpm);
  if (d.angles_problem == AnglesProblem::kNone) {
    decoder_.set_calibration(make_calibration(d.vertical_angles_rad, d.distance_lsb_m, AngleSource::kDifop));
  } else if (decoder_.calibration().source != AngleSource::kDifop && options_.allow_nominal_angles) {
    decoder_.set_calibration(nominal_calibration(d.distance_lsb_m));
  }
  if (last_difop_) {
    *last_difop_ = d;  // string capacity reused
  } else {
    last_difop_ = d;
  }
  return check;
}

void Rs16Stream::finish() {
  reorder_.flush();
  drain_reorder();
  assembler_.finish();
}

bool Rs16Stream::take_scan(Scan& out, ScanInfo* info) {
  if (!assembler_.take(out, info)) return false;
  (out.complete ? counters_.scans_complete : counters_.scans_incomplete) += 1;
  counters_.points += out.points.size();
  return true;
}

LidarClockStatus Rs16Stream::clock_status() const {
  return assess_lidar_clock(last_difop_.has_value(), last_difop_ ? last_difop_->gps_status : 0, last_header_year_,
                            options_.clock);
}

}  // namespace armap::robosense
