#include "armap/daemon/watchdog_gate.hpp"

#include <utility>

namespace armap::daemon {

void WatchdogGate::watch(std::string stage, const std::atomic<std::uint64_t>& heartbeat) {
  stages_.push_back({std::move(stage), &heartbeat, heartbeat.load(std::memory_order_relaxed)});
}

bool WatchdogGate::all_progressed() {
  stalled_.clear();
  for (Stage& stage : stages_) {
    const std::uint64_t now = stage.heartbeat->load(std::memory_order_relaxed);
    if (now == stage.last_seen) stalled_.push_back(stage.name);
    stage.last_seen = now;
  }
  return stalled_.empty();
}

std::string WatchdogGate::stalled_names() const {
  std::string names;
  for (const std::string& name : stalled_) names += (names.empty() ? "" : ", ") + name;
  return names;
}

}  // namespace armap::daemon
