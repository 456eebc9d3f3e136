// The time server's outputs in the order it makes them: its CAN frames and the IMU's SYNC_IN
// pulses (each pulse's TS_IMU_PULSE frame goes out before the IMU message the pulse causes). A
// frame the daemon's receiver cannot take yet (a UNIX datagram socket queues 10) stays at the head
// and is retried, counted, never dropped; what is behind it waits, while the lidars, on their own
// links, go on as scheduled. A head refused for longer than `give_up` means the daemon stopped
// reading: the queue fails with the reason.
#pragma once

#include <linux/can.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>

#include "armap/replay/replay_schedule.hpp"
#include "armap/replay/replay_summary.hpp"
#include "armap/timeserver/can_transport.hpp"
#include "armap/xsens/emulator/mti3_emulator.hpp"

namespace armap::replay::detail {

struct TimeServerAction {
  enum class Kind : std::uint8_t { kFrame, kPulse };
  Kind kind = Kind::kFrame;
  struct can_frame frame {};
  SentPulse pulse;               // kPulse: the message's pulse
  ReplayClock::time_point due{};  // when it was due (its lateness is measured from here)
  HostNs host_ns = 0;            // its recorded host time
  bool answer = false;           // a TS_CAM_FIRED answering the daemon's trigger
};

class TimeServerQueue {
 public:
  using OnSent = std::function<void(const TimeServerAction&, ReplayClock::time_point sent_at)>;
  enum class Flush : std::uint8_t { kEmpty, kBlocked, kFailed };

  // can_end: how the daemon's end is named in the failure ("UNIX socket @armap-can").
  TimeServerQueue(timeserver::CanTransport& can, xsens::emulator::Mti3Emulator& emulator,
                  std::chrono::milliseconds give_up, std::string can_end, OnSent on_sent);

  void push(const TimeServerAction& action) { queue_.push_back(action); }
  // Sends from the head while the receiver takes frames.
  Flush flush();

  bool empty() const { return queue_.empty(); }
  std::uint64_t retries() const { return retries_; }
  const std::string& error() const { return error_; }

 private:
  timeserver::CanTransport& can_;
  xsens::emulator::Mti3Emulator& emulator_;
  std::chrono::milliseconds give_up_;
  std::string can_end_;
  OnSent on_sent_;
  std::deque<TimeServerAction> queue_;
  bool head_refused_ = false;
  ReplayClock::time_point head_first_refused_{};
  std::uint64_t retries_ = 0;
  std::string error_;
};

}  // namespace armap::replay::detail
