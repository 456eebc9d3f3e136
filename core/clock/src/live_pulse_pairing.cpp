#include "armap/clock/live_pulse_pairing.hpp"

namespace armap::clock {

void LivePulsePairing::on_pulse(std::uint64_t seq, HostNs host_ns) {
  if (!pulses_.empty() && seq <= pulses_.back().seq) pulses_.clear();  // a restarted time server
  pulses_.push_back({seq, host_ns});
  while (pulses_.size() > params_.keep_pulses) pulses_.pop_front();
}

std::optional<HostNs> LivePulsePairing::arrival_of(std::uint64_t seq) const {
  if (pulses_.empty()) return std::nullopt;
  // The received pulse nearest in sequence; most lookups hit the newest few.
  const Pulse* nearest = &pulses_.back();
  for (auto it = pulses_.rbegin(); it != pulses_.rend(); ++it) {
    const auto distance = [&](const Pulse& q) { return q.seq > seq ? q.seq - seq : seq - q.seq; };
    if (distance(*it) < distance(*nearest)) nearest = &*it;
    if (it->seq <= seq) break;
  }
  const auto steps = static_cast<HostNs>(seq) - static_cast<HostNs>(nearest->seq);
  return nearest->host_ns + steps * params_.pulse_period_ns;
}

const LivePulsePairing::Pulse* LivePulsePairing::newest_before(HostNs host_ns) const {
  for (auto it = pulses_.rbegin(); it != pulses_.rend(); ++it) {
    if (it->host_ns <= host_ns) return &*it;
  }
  return nullptr;
}

std::optional<std::uint64_t> LivePulsePairing::pair(std::uint16_t packet_counter, HostNs host_ns) {
  // PacketCounter is 16 bits; unwrap it against the previous message's.
  if (!have_counter_) {
    counter_ = packet_counter;
    have_counter_ = true;
  } else {
    const auto low = static_cast<std::uint16_t>(counter_ & 0xFFFF);
    counter_ += static_cast<std::uint16_t>(packet_counter - low);
  }
  const auto answers_in_time = [&](HostNs pulse_ns) {
    return pulse_ns <= host_ns && host_ns - pulse_ns <= params_.max_answer_delay_ns;
  };
  if (anchored_ && counter_ >= anchor_counter_) {
    const std::uint64_t seq = anchor_seq_ + (counter_ - anchor_counter_);
    if (const auto arrival = arrival_of(seq); arrival && answers_in_time(*arrival)) {
      ++stats_.paired;
      return seq;
    }
  }
  const Pulse* p = newest_before(host_ns);
  if (p == nullptr || !answers_in_time(p->host_ns)) {
    ++stats_.unpaired;
    return std::nullopt;
  }
  if (anchored_) ++stats_.reanchors;
  anchored_ = true;
  anchor_seq_ = p->seq;
  anchor_counter_ = counter_;
  ++stats_.paired;
  return p->seq;
}

}  // namespace armap::clock
