#include "armap/robosense/sequence_tracker.hpp"

#include <cmath>

namespace armap::robosense {

SequenceStep SequenceTracker::observe(std::uint32_t sequence, TstUs header_tst_us, double packet_duration_us) {
  SequenceStep step;
  if (have_last_) {
    // Two zero counters in a row: this unit does not count (MAN16 "reserved"); use time instead.
    if (sequence == 0 && last_sequence_ == 0) counter_absent_ = true;
    if (sequence != 0) counter_absent_ = false;
    if (counter_absent_) {
      const double dt_us = static_cast<double>(header_tst_us - last_tst_us_);
      if (dt_us <= 0) {
        step.reset = true;
      } else {
        const double packets = std::round(dt_us / packet_duration_us);
        if (packets > kMaxPlausibleGap) {
          step.reset = true;
        } else if (packets > 1) {
          step.lost = static_cast<std::uint32_t>(packets) - 1;
        }
      }
    } else {
      const std::uint32_t d = sequence - (last_sequence_ + 1U);  // modulo 2^32: the counter wraps
      if (d > kMaxPlausibleGap) {
        step.reset = true;
      } else {
        step.lost = d;
      }
    }
  }
  have_last_ = true;
  last_sequence_ = sequence;
  last_tst_us_ = header_tst_us;
  return step;
}

}  // namespace armap::robosense
