#include "armap/bundle/imu_pulse_pairing.hpp"

#include "armap/io/byte_order.hpp"

namespace armap::bundle {

std::uint64_t CounterUnwrapper::unwrap(std::uint64_t raw) {
  raw %= modulus_;
  if (!have_) {
    have_ = true;
    last_ = raw;
    return last_;
  }
  // Forward distance modulo the counter width: counters only go forward.
  const std::uint64_t last_raw = last_ % modulus_;
  const std::uint64_t step = (raw + modulus_ - last_raw) % modulus_;
  last_ += step;
  return last_;
}

PulseTimeline::PulseTimeline(const std::string& can_log_path, std::uint16_t pulse_can_id, int pulse_hz)
    : reader_(std::make_unique<io::CandumpReader>(can_log_path)),
      pulse_id_(pulse_can_id),
      nominal_period_ns_(kNsPerSecond / (pulse_hz > 0 ? pulse_hz : 100)) {}

bool PulseTimeline::read_next_pulse() {
  if (ended_) return false;
  io::CanLogRecord rec;
  while (reader_->next(rec)) {
    if (rec.extended || rec.rtr || rec.can_id != pulse_id_ || rec.dlc != 8) continue;
    const std::uint32_t seq_raw = io::load_le32(rec.data.data());  // little-endian payload (rig.md)
    PulseTime p;
    p.seq = seq_unwrap_.unwrap(seq_raw);
    p.host_ns = rec.host_ns;
    p.logged = true;
    window_.push_back(p);
    return true;
  }
  ended_ = true;
  return false;
}

std::optional<std::uint64_t> PulseTimeline::first_seq() {
  if (window_.empty() && !read_next_pulse()) return std::nullopt;
  return window_.front().seq;
}

std::optional<PulseTime> PulseTimeline::time_of(std::uint64_t seq) {
  // Drop pulses that no later question can need (keep one before seq for interpolation).
  while (window_.size() >= 2 && window_[1].seq <= seq) window_.pop_front();
  while (window_.empty() || window_.back().seq < seq) {
    if (!read_next_pulse()) break;
    while (window_.size() >= 2 && window_[1].seq <= seq) window_.pop_front();
  }
  if (window_.empty()) return std::nullopt;
  const PulseTime& a = window_.front();
  if (a.seq == seq) return a;
  if (seq < a.seq) {
    // Before the first logged pulse: extrapolate at the nominal rate.
    return PulseTime{seq, a.host_ns - static_cast<HostNs>(a.seq - seq) * nominal_period_ns_, false};
  }
  if (window_.size() < 2) return std::nullopt;  // past the last logged pulse
  const PulseTime& b = window_[1];
  const double f = static_cast<double>(seq - a.seq) / static_cast<double>(b.seq - a.seq);
  return PulseTime{seq, a.host_ns + static_cast<HostNs>(f * static_cast<double>(b.host_ns - a.host_ns)), false};
}

}  // namespace armap::bundle
