// Packet loss from the MSOP packet counter (bytes 1242..1245, +1 per packet; sensors.md §1.2 and
// the real capture: no gaps in 3000 packets). MAN16 calls those bytes "reserved", so a unit whose
// counter stays 0 falls back to the header-time gap.
#pragma once

#include <cstdint>

#include "armap/types/time.hpp"

namespace armap::robosense {

struct SequenceStep {
  std::uint32_t lost = 0;  // packets missing before this one
  bool reset = false;      // counter went backwards, repeated or jumped implausibly: not loss, a break
};

class SequenceTracker {
 public:
  // A jump above this is a counter reset (lidar reboot), not loss: ~22 min of packets at 750/s.
  static constexpr std::uint32_t kMaxPlausibleGap = 1'000'000;

  // packet_duration_us: nominal spacing of packets (1332 single / 666 dual at 600 rpm).
  SequenceStep observe(std::uint32_t sequence, TstUs header_tst_us, double packet_duration_us);
  void reset() { *this = SequenceTracker(); }
  bool counter_absent() const { return counter_absent_; }

 private:
  bool have_last_ = false;
  bool counter_absent_ = false;
  std::uint32_t last_sequence_ = 0;
  TstUs last_tst_us_ = 0;
};

}  // namespace armap::robosense
