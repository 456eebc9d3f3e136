// Whether the daemon may tell systemd it is alive: WATCHDOG=1 only when every pipeline stage has
// progressed since the last time, so a stage stuck in a loop or a deadlock stops the keep-alives
// and systemd restarts the daemon (WatchdogSec=), while a healthy main thread alone does not.
//
// A stage's heartbeat is a counter it increments every turn of its loop, also a turn that found
// no data (a poll timeout): a sensor gone quiet is a health report, not a hung daemon.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace armap::daemon {

class WatchdogGate {
 public:
  // Registers a stage. The counter must outlive the gate; the stage increments it with relaxed
  // order (heartbeat.fetch_add(1, std::memory_order_relaxed)). Register every stage before the
  // first all_progressed(); the gate itself is used by one thread.
  void watch(std::string stage, const std::atomic<std::uint64_t>& heartbeat);

  // True when every registered heartbeat advanced since the previous call (since its registration
  // for the first call). True with no stage registered.
  bool all_progressed();

  // The stages that had not advanced at the latest all_progressed(), in registration order.
  const std::vector<std::string>& stalled() const noexcept { return stalled_; }
  // The same, for a log line: "imu_rx, lidar0_rx"; empty when none.
  std::string stalled_names() const;

  std::size_t stage_count() const noexcept { return stages_.size(); }

 private:
  struct Stage {
    std::string name;
    const std::atomic<std::uint64_t>* heartbeat;
    std::uint64_t last_seen;
  };
  std::vector<Stage> stages_;
  std::vector<std::string> stalled_;
};

}  // namespace armap::daemon
