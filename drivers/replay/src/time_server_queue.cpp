#include "time_server_queue.hpp"

#include <cstring>
#include <utility>

namespace armap::replay::detail {

TimeServerQueue::TimeServerQueue(timeserver::CanTransport& can, xsens::emulator::Mti3Emulator& emulator,
                                 std::chrono::milliseconds give_up, std::string can_end, OnSent on_sent)
    : can_(can), emulator_(emulator), give_up_(give_up), can_end_(std::move(can_end)), on_sent_(std::move(on_sent)) {}

TimeServerQueue::Flush TimeServerQueue::flush() {
  if (!error_.empty()) return Flush::kFailed;
  while (!queue_.empty()) {
    const TimeServerAction& a = queue_.front();
    const auto at = ReplayClock::now();  // lateness is taken at the send, as for the lidars
    if (a.kind == TimeServerAction::Kind::kFrame) {
      const timeserver::CanSendStatus s = can_.send(a.frame);
      if (s == timeserver::CanSendStatus::kFailed) {
        error_ = "sending a CAN frame to the daemon's " + can_end_ + " failed: " + std::strerror(can_.stats().last_errno);
        return Flush::kFailed;
      }
      if (s == timeserver::CanSendStatus::kWouldBlock) {
        ++retries_;
        if (!head_refused_) {
          head_refused_ = true;
          head_first_refused_ = at;
        } else if (at - head_first_refused_ > give_up_) {
          error_ = "the daemon's " + can_end_ + " took no CAN frame for " + std::to_string(give_up_.count()) +
                   " ms (its queue stayed full, or nothing is bound there): is the daemon running with this rig?";
          return Flush::kFailed;
        }
        return Flush::kBlocked;
      }
    } else {
      emulator_.pulse();
    }
    head_refused_ = false;
    on_sent_(a, at);
    queue_.pop_front();
  }
  return Flush::kEmpty;
}

}  // namespace armap::replay::detail
