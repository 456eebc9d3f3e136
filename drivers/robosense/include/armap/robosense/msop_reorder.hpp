// Puts one RS-16's MSOP packets back in the order of their packet counter (bytes 1242..1245, +1
// per packet) before scan assembly, and drops datagrams that arrive twice. UDP may reorder or
// duplicate datagrams; without this a swapped pair splits a rotation in two (its azimuth goes
// back, which the assembler takes for the cut) and a duplicate adds its points twice.
//
// Window: kWindow = 8 packets may be held while one is missing. Why 8 (sensors.md §1.1, rig.md):
// the RS-16 sends one MSOP every 1.333 ms (0.667 ms in dual return) from one source port, over a
// point-to-point Ethernet link. One flow keeps its order through a switch; what reorders it is the
// host side (RSS queue or IRQ moves, a software bridge, a virtual NIC), which displaces a datagram
// by one or a few places. 8 packets (10.7 ms single return, 5.3 ms dual) covers that with room and
// is about a tenth of a rotation (75 packets at 600 rpm), so a packet that is really lost holds the
// stream back by 10.7 ms only. In order, nothing is held or copied.
//
// Outcomes, counted (Counters):
//   - reordered: a packet that came after later ones and was put back in its place;
//   - duplicates: the same counter and header time as a packet held or recently passed on (dropped);
//   - late: behind the window's start and never passed on: given up as lost before it came. It is
//     dropped, never merged into a rotation already assembled; it stays counted as lost (the gap
//     was charged to the stream's loss when the window gave up on it).
// A counter jump back beyond the recent history, or forward beyond SequenceTracker's plausible
// gap, is a counter reset (lidar reboot): the held packets go on, then the new one (the tracker
// then sees the reset). A unit whose counter stays 0 (MAN16 calls those bytes reserved) is passed
// through unsorted. No allocation: slots are a fixed array.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "armap/robosense/msop_decoder.hpp"
#include "armap/robosense/rs16_protocol.hpp"

namespace armap::robosense {

class MsopReorderBuffer {
 public:
  static constexpr std::size_t kWindow = 8;    // packets held at most while one is missing
  static constexpr std::size_t kHistory = 64;  // counters passed on, remembered to spot duplicates

  struct Counters {
    std::uint64_t reordered = 0;
    std::uint64_t duplicates = 0;
    std::uint64_t late = 0;
  };

  // Offers a packet that MsopDecoder::inspect accepted. Its bytes are copied only if it must wait.
  void push(const MsopPacket& packet);
  // The next packet that may go on, in counter order, or nullptr. Valid until the next push().
  const MsopPacket* next();
  // End of input or a break in the stream: next() hands out every held packet, in counter order.
  void flush();
  // Forgets everything (held packets are dropped): after a change of packet layout.
  void reset();

  const Counters& counters() const { return counters_; }
  std::size_t held() const { return held_; }

 private:
  struct Slot {
    std::array<std::uint8_t, kPacketSize> bytes{};
    MsopPacket packet;
    bool used = false;
  };
  struct Passed {
    std::uint32_t sequence = 0;
    TstUs tst_us = 0;
  };

  void hold(const MsopPacket& packet, bool after_flush);
  void passed_on(const MsopPacket& packet);
  bool in_history(std::uint32_t sequence, TstUs tst_us, bool& same_packet) const;
  const MsopPacket* release(std::size_t slot);

  // kWindow waiting, one more that overflows the window, one that waits for a flush (reset).
  std::array<Slot, kWindow + 2> slots_{};
  std::size_t held_ = 0;
  int after_flush_ = -1;  // slot of a packet that goes on once everything held went (counter reset)
  const MsopPacket* direct_ = nullptr;  // the packet just pushed, in order: passed on without a copy
  bool have_next_ = false;
  std::uint32_t next_sequence_ = 0;  // the counter expected next
  bool flushing_ = false;
  std::array<Passed, kHistory> history_{};
  std::size_t history_count_ = 0, history_head_ = 0;
  Counters counters_;
};

}  // namespace armap::robosense
