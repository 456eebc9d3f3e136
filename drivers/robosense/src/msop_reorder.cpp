#include "armap/robosense/msop_reorder.hpp"

#include <cstring>

#include "armap/robosense/sequence_tracker.hpp"

namespace armap::robosense {

void MsopReorderBuffer::push(const MsopPacket& packet) {
  const std::uint32_t sequence = packet.header.sequence;
  // Signed distance from the counter expected next, modulo 2^32 (the counter wraps).
  const auto ahead = static_cast<std::int32_t>(sequence - next_sequence_);
  const bool counter_absent = sequence == 0 && have_next_ && next_sequence_ == 1 && held_ == 0;
  if (!have_next_ || ahead == 0 || counter_absent) {
    if (have_next_ && ahead == 0 && held_ > 0) ++counters_.reordered;  // the one the held packets wait for
    direct_ = &packet;
    return;
  }
  if (ahead > 0 && static_cast<std::uint32_t>(ahead) <= SequenceTracker::kMaxPlausibleGap) {
    for (const Slot& s : slots_) {
      if (s.used && s.packet.header.sequence == sequence) {
        ++counters_.duplicates;
        return;
      }
    }
    hold(packet, false);  // next() gives up on the missing ones once more than kWindow wait
    return;
  }
  if (ahead < 0 && static_cast<std::size_t>(-static_cast<std::int64_t>(ahead)) <= kHistory) {
    bool same_packet = false;
    if (!in_history(sequence, packet.header.tst_us, same_packet)) {
      ++counters_.late;  // given up as lost before it came: never merged into a finished rotation
      return;
    }
    if (same_packet) {
      ++counters_.duplicates;
      return;
    }
    // The counter of a recent packet with another header time: the counter was reset.
  }
  flushing_ = held_ > 0;
  hold(packet, true);
}

const MsopPacket* MsopReorderBuffer::next() {
  if (direct_ != nullptr) {
    const MsopPacket* p = direct_;
    direct_ = nullptr;
    passed_on(*p);
    return p;
  }
  if (held_ > 0) {
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      if (slots_[i].used && static_cast<int>(i) != after_flush_ &&
          slots_[i].packet.header.sequence == next_sequence_) {
        return release(i);
      }
    }
    if (held_ > kWindow || flushing_) {
      // Give up on the missing counter values: the lowest held one goes on (the gap is loss).
      std::size_t lowest = slots_.size();
      std::uint32_t best = 0;
      for (std::size_t i = 0; i < slots_.size(); ++i) {
        if (!slots_[i].used || static_cast<int>(i) == after_flush_) continue;
        const std::uint32_t distance = slots_[i].packet.header.sequence - next_sequence_;
        if (lowest == slots_.size() || distance < best) {
          lowest = i;
          best = distance;
        }
      }
      return release(lowest);
    }
    return nullptr;
  }
  flushing_ = false;
  if (after_flush_ >= 0) {
    const auto i = static_cast<std::size_t>(after_flush_);
    after_flush_ = -1;
    slots_[i].used = false;
    passed_on(slots_[i].packet);
    return &slots_[i].packet;
  }
  return nullptr;
}

void MsopReorderBuffer::flush() { flushing_ = held_ > 0 || after_flush_ >= 0; }

void MsopReorderBuffer::reset() {
  for (Slot& s : slots_) s.used = false;
  held_ = 0;
  after_flush_ = -1;
  direct_ = nullptr;
  have_next_ = false;
  flushing_ = false;
  history_count_ = history_head_ = 0;
}

void MsopReorderBuffer::hold(const MsopPacket& packet, bool after_flush) {
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = slots_[i];
    if (s.used) continue;
    std::memcpy(s.bytes.data(), packet.bytes, s.bytes.size());
    s.packet = packet;
    s.packet.bytes = s.bytes.data();
    s.used = true;
    if (after_flush) {
      after_flush_ = static_cast<int>(i);
    } else {
      ++held_;
    }
    return;
  }
  ++counters_.late;  // only when the caller did not drain next(): no room to wait
}

const MsopPacket* MsopReorderBuffer::release(std::size_t slot) {
  slots_[slot].used = false;
  --held_;
  passed_on(slots_[slot].packet);
  return &slots_[slot].packet;
}

void MsopReorderBuffer::passed_on(const MsopPacket& packet) {
  have_next_ = true;
  next_sequence_ = packet.header.sequence + 1U;
  history_[history_head_] = {packet.header.sequence, packet.header.tst_us};
  history_head_ = (history_head_ + 1) % kHistory;
  if (history_count_ < kHistory) ++history_count_;
}

bool MsopReorderBuffer::in_history(std::uint32_t sequence, TstUs tst_us, bool& same_packet) const {
  for (std::size_t k = 0; k < history_count_; ++k) {
    const Passed& p = history_[k];
    if (p.sequence == sequence) {
      same_packet = p.tst_us == tst_us;
      return true;
    }
  }
  return false;
}

}  // namespace armap::robosense
