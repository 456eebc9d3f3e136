// TST of IMU pulses by unwrapped sequence number, for the IMU messages that answer them.
//
// Logged pulses are dated by PpsOffsetResolver; a pulse whose TS_IMU_PULSE frame was lost (the
// bundle reader pairs its answer by PacketCounter and interpolates its host time) still has an
// exact TST: the train is phase-locked to PPS (rig.md: pulse n of a second at n * 1e6 / pulse_hz
// us) and the sequence grows by one per pulse, so it lies a whole number of periods from any
// dated pulse. The nearest dated pulse is used, so a sequence break (time-server restart) only
// misdates the pulses between the break and the next dated one.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

#include "armap/types/time.hpp"

namespace armap::bundle_input {

class PulseTstTable {
 public:
  explicit PulseTstTable(int pulse_hz, std::size_t keep = 256);
  void add(std::uint64_t seq, TstUs tst_us);
  struct Lookup {
    TstUs tst_us = 0;
    bool dated = false;  // false: a whole number of periods from the nearest dated pulse
  };
  // nullopt before any pulse was dated.
  std::optional<Lookup> tst_of(std::uint64_t seq) const;

 private:
  struct Entry {
    std::uint64_t seq;
    TstUs tst_us;
  };
  TstUs period_us_;
  std::size_t keep_;
  std::deque<Entry> entries_;  // increasing seq
};

}  // namespace armap::bundle_input
